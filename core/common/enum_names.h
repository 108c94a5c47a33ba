#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace digihead {

/// One row of an enum's name table: naming a value and parsing a name read the same table, so they cannot drift apart.
template <typename Enum>
struct EnumName {
  Enum value;
  std::string_view name;
};

/// The name of `value`; `fallback` for a value the table lacks (an out-of-range cast).
template <typename Enum, std::size_t N>
std::string enumName(const EnumName<Enum> (&names)[N], Enum value, std::string_view fallback = "?") {
  for (const EnumName<Enum>& n : names)
    if (n.value == value) return std::string(n.name);
  return std::string(fallback);
}

/// The value named `name`. @throws std::invalid_argument "unknown <what> '<name>' (<expected>)"
template <typename Enum, std::size_t N>
Enum enumFromName(const EnumName<Enum> (&names)[N], std::string_view name, std::string_view what,
                  std::string_view expected) {
  for (const EnumName<Enum>& n : names)
    if (n.name == name) return n.value;
  throw std::invalid_argument("unknown " + std::string(what) + " '" + std::string(name) + "' (" + std::string(expected) +
                              ")");
}

}  // namespace digihead
