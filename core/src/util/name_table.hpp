// An enum's names as a table indexed by its values (0, 1, 2, ...): the name
// of a value and the value of a name, so each enum's names are written once.
#pragma once

#include <cstddef>
#include <cstring>

namespace magcal::detail {

// "unknown" for a value past the table (a cast from a bad integer).
template <typename Enum, std::size_t N>
const char* enum_name(const char* const (&names)[N], Enum e) noexcept {
  const auto i = static_cast<std::size_t>(e);
  return i < N ? names[i] : "unknown";
}

// False (and *out untouched) for a null pointer or a name not in the table.
template <typename Enum, std::size_t N>
bool parse_enum(const char* const (&names)[N], const char* name, Enum* out) noexcept {
  if (!name || !out) return false;
  for (std::size_t i = 0; i < N; ++i)
    if (std::strcmp(name, names[i]) == 0) return *out = static_cast<Enum>(i), true;
  return false;
}

}  // namespace magcal::detail
