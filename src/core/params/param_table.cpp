#include "pole_quad/params/param_table.h"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <sstream>

namespace pole_quad {
namespace params {

namespace detail {
Value read(const Entry& e, const void* member) {
  Value v;
  if (e.type == Type::kString) {
    v.text = *static_cast<const std::string*>(member);
  } else {
    v.number = e.get_number(member);
    if (e.type == Type::kEnum) {
      const int i = static_cast<int>(v.number);
      if (i >= 0 && i < static_cast<int>(e.choices.size())) v.text = e.choices[i];
    }
  }
  return v;
}
}  // namespace detail

std::string formatNumber(double v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

std::string formatValue(const Entry& e, const Value& v) {
  switch (e.type) {
    case Type::kBool:
      return v.number != 0.0 ? "true" : "false";
    case Type::kString:
    case Type::kEnum:
      return v.text;
    default:
      return formatNumber(v.number);
  }
}

namespace {
std::string choiceList(const std::vector<std::string>& c, const char* last_sep) {
  std::string s;
  for (std::size_t i = 0; i < c.size(); ++i) {
    if (i > 0) s += (i + 1 == c.size()) ? last_sep : ", ";
    s += c[i];
  }
  return s;
}
}  // namespace

std::string formatRange(const Entry& e) {
  if (e.type == Type::kEnum || (e.type == Type::kString && !e.choices.empty())) {
    std::string s;
    for (std::size_t i = 0; i < e.choices.size(); ++i) s += (i ? ", " : "") + e.choices[i];
    return s;
  }
  if (!e.isNumber()) return "";
  if (std::isinf(e.range.min) && std::isinf(e.range.max)) return "";
  return std::string(e.range.min_open ? "(" : "[") + formatNumber(e.range.min) + ", " +
         formatNumber(e.range.max) + "]";
}

bool inRange(const Entry& e, double v) {
  const bool above = e.range.min_open ? v > e.range.min : v >= e.range.min;
  return above && v <= e.range.max;  // NaN: false
}

bool parseText(const Entry& e, const std::string& text, Value* out, std::string* error) {
  auto refuse = [&](const std::string& why) {
    *error = e.name + " = '" + text + "' (" + why + ")";
    return false;
  };
  switch (e.type) {
    case Type::kBool:
      // YAML 1.2's core schema and the spellings rosparam (YAML 1.1) also takes.
      if (text == "true" || text == "True" || text == "TRUE") {
        out->number = 1.0;
      } else if (text == "false" || text == "False" || text == "FALSE") {
        out->number = 0.0;
      } else {
        return refuse("must be true or false");
      }
      return true;
    case Type::kString:
      out->text = text;
      return true;
    case Type::kEnum:
      for (std::size_t i = 0; i < e.choices.size(); ++i) {
        if (text == e.choices[i]) {
          out->number = static_cast<double>(i);
          out->text = text;
          return true;
        }
      }
      return refuse("must be " + choiceList(e.choices, " or "));
    default: {
      const char* begin = text.c_str();
      char* end = nullptr;
      errno = 0;
      const double v = std::strtod(begin, &end);
      if (text.empty() || end == begin || *end != '\0' || errno == ERANGE) {
        return refuse("must be a number");
      }
      out->number = v;
      return true;
    }
  }
}

bool assign(const Entry& e, void* object, const Value& v, std::string* error) {
  void* member = e.field(object);
  if (e.type == Type::kString) {
    *static_cast<std::string*>(member) = v.text;
    return true;
  }
  if (e.type == Type::kInt) {
    // A conversion of a fraction or an out-of-range double to an int is undefined.
    if (!(std::isfinite(v.number) && v.number == std::floor(v.number) && v.number >= e.type_min &&
          v.number <= e.type_max)) {
      *error = e.name + " = " + formatNumber(v.number) + " (must be an integer in [" +
               formatNumber(e.type_min) + ", " + formatNumber(e.type_max) + "])";
      return false;
    }
  }
  if (e.type == Type::kEnum &&
      !(v.number >= 0.0 && v.number < static_cast<double>(e.choices.size()))) {
    *error = e.name + " = " + formatNumber(v.number) + " (must be " +
             choiceList(e.choices, " or ") + ")";
    return false;
  }
  e.set_number(member, v.number);
  return true;
}

Errors validateEntries(const std::vector<Entry>& entries, const void* object) {
  Errors errors;
  for (const Entry& e : entries) {
    const Value v = detail::read(e, e.field(const_cast<void*>(object)));
    if (e.isNumber()) {
      if (!inRange(e, v.number)) {
        errors.push_back(e.name + " = " + formatNumber(v.number) + " (must be in " +
                         formatRange(e) + ")");
      }
    } else if (e.type == Type::kString && !e.choices.empty()) {
      bool known = false;
      for (const std::string& c : e.choices) known = known || c == v.text;
      if (!known) {
        errors.push_back(e.name + " = " + v.text + " (must be " + choiceList(e.choices, " or ") +
                         ")");
      }
    }
  }
  return errors;
}

}  // namespace params
}  // namespace pole_quad
