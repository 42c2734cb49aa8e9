// The ROS loader of the parameter tables (pole_quad/params/param_table.h): the one function that
// reads a table's parameters from a node's private namespace into its core struct, the one
// that applies a dynamic_reconfigure Config's reconfigurable entries to it, and the start-up
// check of a node's tables (configErrors), so that a node's loader names only its tables.
#pragma once

#include <ros/node_handle.h>

#include <boost/any.hpp>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

#include "pole_quad/params/param_table.h"

namespace pole_quad {
namespace nodelets_ros {

namespace detail {

inline std::string describe(XmlRpc::XmlRpcValue& x) {
  switch (x.getType()) {
    case XmlRpc::XmlRpcValue::TypeBoolean:
      return static_cast<bool>(x) ? "true" : "false";
    case XmlRpc::XmlRpcValue::TypeInt:
      return std::to_string(static_cast<int>(x));
    case XmlRpc::XmlRpcValue::TypeDouble:
      return params::formatNumber(static_cast<double>(x));
    case XmlRpc::XmlRpcValue::TypeString:
      return "'" + static_cast<std::string>(x) + "'";
    case XmlRpc::XmlRpcValue::TypeStruct:
      return "a map";
    case XmlRpc::XmlRpcValue::TypeArray:
      return "a list";
    default:
      return "a value of another type";
  }
}

inline const char* expected(params::Type t) {
  switch (t) {
    case params::Type::kBool:
      return "must be true or false";
    case params::Type::kString:
    case params::Type::kEnum:
      return "must be a string";
    default:
      return "must be a number";
  }
}

// x as the entry's value; false when its type does not fit (an int is taken for a double, 0 or
// 1 for a bool: what rosparam makes of "1" in a launch file).
inline bool toValue(const params::Entry& e, XmlRpc::XmlRpcValue& x, params::Value* v,
                    std::string* error) {
  using X = XmlRpc::XmlRpcValue;
  const X::Type t = x.getType();
  switch (e.type) {
    case params::Type::kBool:
      if (t == X::TypeBoolean) {
        v->number = static_cast<bool>(x) ? 1.0 : 0.0;
        return true;
      }
      if (t == X::TypeInt && (static_cast<int>(x) == 0 || static_cast<int>(x) == 1)) {
        v->number = static_cast<int>(x);
        return true;
      }
      break;
    case params::Type::kInt:
    case params::Type::kDouble:
      if (t == X::TypeInt) {
        v->number = static_cast<int>(x);
        return true;
      }
      if (t == X::TypeDouble) {
        v->number = static_cast<double>(x);
        return true;
      }
      break;
    case params::Type::kString:
      if (t == X::TypeString) {
        v->text = static_cast<std::string>(x);
        return true;
      }
      break;
    case params::Type::kEnum:
      if (t == X::TypeString) return params::parseText(e, static_cast<std::string>(x), v, error);
      break;
  }
  *error = e.name + " = " + describe(x) + " (" + expected(e.type) + ")";
  return false;
}

}  // namespace detail

// Reads every entry present in the private namespace into *object (absent keys keep its value);
// returns one message per value of the wrong type (the member is left as it was). Ranges are
// checked by validate(), not here.
inline std::vector<std::string> loadEntries(const ros::NodeHandle& pnh,
                                            const std::vector<params::Entry>& entries,
                                            void* object) {
  std::vector<std::string> errors;
  for (const params::Entry& e : entries) {
    XmlRpc::XmlRpcValue x;
    if (!pnh.getParam(e.name, x)) continue;
    params::Value v;
    std::string error;
    if (!detail::toValue(e, x, &v, &error) || !params::assign(e, object, v, &error)) {
      errors.push_back(error);
    }
  }
  return errors;
}

template <class S>
std::vector<std::string> loadParams(const ros::NodeHandle& pnh, const params::Table<S>& table,
                                    S* object) {
  return loadEntries(pnh, table.entries(), object);
}

// The table's reconfigurable entries from a dynamic_reconfigure Config (the generated class's
// parameter descriptions carry the names, equal to the table's: test_param_tables).
template <class Config, class S>
void applyReconfigurable(const Config& c, const params::Table<S>& table, S* object) {
  for (const auto& d : Config::__getParamDescriptions__()) {
    const params::Entry* e = table.find(d->name);
    if (e == nullptr || e->change != params::Change::kReconfigurable) continue;
    boost::any a;
    d->getValue(c, a);
    params::Value v;
    std::string error;
    if (const bool* b = boost::any_cast<bool>(&a)) {
      v.number = *b ? 1.0 : 0.0;
    } else if (const int* i = boost::any_cast<int>(&a)) {
      v.number = *i;
    } else if (const double* x = boost::any_cast<double>(&a)) {
      v.number = *x;
    } else if (const std::string* s = boost::any_cast<std::string>(&a)) {
      v.text = *s;
      if (e->type == params::Type::kEnum && !params::parseText(*e, *s, &v, &error)) continue;
    } else {
      continue;
    }
    params::assign(*e, object, v, &error);  // the .cfg's range keeps it representable
  }
}

inline void append(std::vector<std::string>* to, const std::vector<std::string>& from) {
  to->insert(to->end(), from.begin(), from.end());
}

// The table's struct as the private namespace sets it (absent keys keep the struct's defaults);
// a value of the wrong type leaves its member at the default and is appended to *errors.
template <class S>
S load(const ros::NodeHandle& pnh, const params::Table<S>& table,
       std::vector<std::string>* errors = nullptr) {
  S s;
  const std::vector<std::string> e = loadParams(pnh, table, &s);
  if (errors) append(errors, e);
  return s;
}

namespace detail {

// The core's validate(S) where S's area declares one (the table's ranges plus the cross-field
// checks: estimation, control, vision, mikrokopter, geometry's camera), else the table's ranges.
template <class S, class = void>
struct HasCoreValidate : std::false_type {};
template <class S>
struct HasCoreValidate<S, std::void_t<decltype(validate(std::declval<const S&>()))>>
    : std::true_type {};

template <class S>
std::vector<std::string> validated(const params::Table<S>& table, const S& s) {
  if constexpr (HasCoreValidate<S>::value) {
    return validate(s);
  } else {
    return params::validate(table, s);
  }
}

}  // namespace detail

// The start-up check of a node's parameters: for each table in turn, its values of the wrong
// type, then those out of range or inconsistent. Empty: the node may start. (The node's header
// asserts HasCoreValidate for each struct with cross-field checks, so that a missing
// declaration cannot quietly drop them.)
template <class... S>
std::vector<std::string> configErrors(const ros::NodeHandle& pnh,
                                      const params::Table<S>&... tables) {
  std::vector<std::string> e;
  (append(&e, detail::validated(tables, load(pnh, tables, &e))), ...);
  return e;
}

}  // namespace nodelets_ros
}  // namespace pole_quad
