// The printable name of an enumerator (diagnostics keys, log lines, test messages): one table
// per enum, in declaration order, beside the function that names it. A value outside the table
// (an integer cast to the enum) is "unknown" rather than undefined behaviour; the caller's
// static_assert on the table's size against its last enumerator makes an enumerator added
// without a name a compile error.
#pragma once

#include <array>
#include <cstddef>

namespace pole_quad {
namespace util {

template <typename E, std::size_t N>
const char* enumName(E e, const std::array<const char*, N>& names) {
  const auto i = static_cast<std::size_t>(e);
  return i < N ? names[i] : "unknown";
}

// The number of enumerators of an enum whose last one is `last` (values from 0, contiguous).
template <typename E>
constexpr std::size_t enumCount(E last) {
  return static_cast<std::size_t>(last) + 1;
}

}  // namespace util
}  // namespace pole_quad
