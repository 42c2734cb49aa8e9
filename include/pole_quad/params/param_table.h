// One declaration per parameter (as PX4's module.yaml): a table per parameter struct names each
// parameter as the nodes read it (the ROS parameter name, "a/b" for a nested key), the member it
// fills, its range, unit, description and whether it may change in flight. The default is not
// written in the table: it is read from the struct's own default member initialiser, so there
// is one place for it. From the tables come the ROS loader (src/ros_adapters/param_table_ros.h),
// the YAML loader (param_yaml.h), the range checks (validate below) and docs/parameters.md;
// test/unit/test_param_tables.cpp holds cfg/*.cfg and config/*.yaml to them. ROS-free.
#pragma once

#include <functional>
#include <limits>
#include <string>
#include <type_traits>
#include <utility>
#include <vector>

namespace pole_quad {
namespace params {

enum class Type { kBool, kInt, kDouble, kString, kEnum };
// kReconfigurable: also in the node's cfg/*.cfg (dynamic_reconfigure), applied in flight.
enum class Change { kStartup, kReconfigurable };

// [min, max], or (min, max] when min_open (a noise or a period that must not be 0). Numbers only.
struct Range {
  double min = -std::numeric_limits<double>::infinity();
  double max = std::numeric_limits<double>::infinity();
  bool min_open = false;
};
inline Range closed(double lo, double hi) { return Range{lo, hi, false}; }
inline Range positive(double hi) { return Range{0.0, hi, true}; }
inline Range any() { return Range{}; }

// A parameter's value outside an object: numbers (bool, int, enum index too) or text.
struct Value {
  double number = 0.0;
  std::string text;
};

// One parameter, independent of its struct's type (the field accessor is type-erased so that
// the loaders and the docs generator are plain functions, not templates over every struct).
struct Entry {
  std::string name;
  Type type = Type::kDouble;
  Range range;
  std::string unit;
  Change change = Change::kStartup;
  std::string description;
  // kEnum: the names of the enum's values 0, 1, ...; kString: the accepted values (empty: any).
  std::vector<std::string> choices;
  Value default_value;  // read from a value-initialised struct
  // Limits of the member's C++ type (an int is refused beyond them before it is converted).
  double type_min = -std::numeric_limits<double>::infinity();
  double type_max = std::numeric_limits<double>::infinity();

  std::function<void*(void*)> field;  // the member inside an object of the table's struct
  double (*get_number)(const void* member) = nullptr;
  void (*set_number)(void* member, double v) = nullptr;

  bool isNumber() const { return type == Type::kInt || type == Type::kDouble; }
};

namespace detail {
template <class T>
double getNumber(const void* m) {
  const T& v = *static_cast<const T*>(m);
  if constexpr (std::is_enum_v<T>) {
    return static_cast<double>(static_cast<std::underlying_type_t<T>>(v));
  } else {
    return static_cast<double>(v);
  }
}
template <class T>
void setNumber(void* m, double v) {
  T& t = *static_cast<T*>(m);
  if constexpr (std::is_enum_v<T>) {
    t = static_cast<T>(static_cast<std::underlying_type_t<T>>(v));
  } else if constexpr (std::is_same_v<T, bool>) {
    t = v != 0.0;
  } else {
    t = static_cast<T>(v);
  }
}
template <class T>
constexpr Type typeOf() {
  if constexpr (std::is_same_v<T, bool>) {
    return Type::kBool;
  } else if constexpr (std::is_same_v<T, std::string>) {
    return Type::kString;
  } else if constexpr (std::is_enum_v<T>) {
    return Type::kEnum;
  } else if constexpr (std::is_integral_v<T>) {
    return Type::kInt;
  } else {
    static_assert(std::is_floating_point_v<T>, "a parameter is a bool, number, enum or string");
    return Type::kDouble;
  }
}
// The value of a member as a Value.
Value read(const Entry& e, const void* object);
}  // namespace detail

// The table of one struct S. Built once (a function-local static), then read-only.
template <class S>
class Table {
 public:
  // `member` is a callable S& -> T& (POLE_QUAD_MEMBER below), so that nested members
  // (horizontal.position_kp) are reached, which one pointer to member cannot express.
  template <class F>
  Table& add(std::string name, F member, Range range, std::string unit, Change change,
             std::string description, std::vector<std::string> choices = {}) {
    using T = std::remove_reference_t<std::invoke_result_t<F, S&>>;
    Entry e;
    e.name = std::move(name);
    e.type = detail::typeOf<T>();
    e.range = range;
    e.unit = std::move(unit);
    e.change = change;
    e.description = std::move(description);
    e.choices = std::move(choices);
    e.field = [member](void* s) -> void* { return &member(*static_cast<S*>(s)); };
    if constexpr (!std::is_same_v<T, std::string>) {
      e.get_number = &detail::getNumber<T>;
      e.set_number = &detail::setNumber<T>;
      if constexpr (std::is_integral_v<T> && !std::is_same_v<T, bool>) {
        e.type_min = static_cast<double>(std::numeric_limits<T>::min());
        e.type_max = static_cast<double>(std::numeric_limits<T>::max());
      }
    }
    finish(&e);
    entries_.push_back(std::move(e));
    return *this;
  }

  // Every entry of a sub-struct's table, its names prefixed (e.g. "imu_gate/"); the defaults
  // are those of S's own initialisers (an S may initialise its members differently).
  template <class Sub, class F>
  Table& include(const Table<Sub>& sub, F member, const std::string& prefix) {
    for (const Entry& inner : sub.entries()) {
      Entry e = inner;
      e.name = prefix + inner.name;
      auto inner_field = inner.field;
      e.field = [member, inner_field](void* s) -> void* {
        return inner_field(&member(*static_cast<S*>(s)));
      };
      finish(&e);
      entries_.push_back(std::move(e));
    }
    return *this;
  }

  const std::vector<Entry>& entries() const { return entries_; }
  const Entry* find(const std::string& name) const {
    for (const Entry& e : entries_)
      if (e.name == name) return &e;
    return nullptr;
  }

 private:
  static void finish(Entry* e) {
    S defaults{};
    e->default_value = detail::read(*e, e->field(&defaults));
  }
  std::vector<Entry> entries_;
};

#define POLE_QUAD_MEMBER(S, m) [](S& s) -> decltype((s.m)) { return s.m; }

using Errors = std::vector<std::string>;

// A number as the messages and docs print it (std::ostream's default: 0.15, 1e-05, nan).
std::string formatNumber(double v);
// The value as YAML / the docs write it: true/false, a number, an enum's name, a string.
std::string formatValue(const Entry& e, const Value& v);
// "[0, 10]", "(0, 5]", "" when unbounded; for an enum or a string with choices: "a, b".
std::string formatRange(const Entry& e);
bool inRange(const Entry& e, double v);

// Text (a YAML scalar, a command-line value) as the entry's type: false with *error
// "name = 'text' (must be ...)" when it is not one.
bool parseText(const Entry& e, const std::string& text, Value* out, std::string* error);
// Writes v into the member of `object`; false with *error when v does not fit the member's
// type (a fraction for an int, an int beyond the type's limits, an unknown choice).
bool assign(const Entry& e, void* object, const Value& v, std::string* error);

// One "name = value (must be ...)" message per entry of `entries` whose value in `object`
// lies outside its range or choices; NaN fails every range.
Errors validateEntries(const std::vector<Entry>& entries, const void* object);

template <class S>
Errors validate(const Table<S>& table, const S& object) {
  return validateEntries(table.entries(), &object);
}

}  // namespace params
}  // namespace pole_quad
