// Enum values by name, from each enum's one table of names (indexed by the value): the CLI, the
// settings JSON and the GUI's saved settings all spell and read them the same way.
#pragma once

#include <array>
#include <cstddef>
#include <optional>
#include <string_view>

namespace reachlab::ik {

// The value whose name is `name`, nullopt when none is.
template <typename Enum, std::size_t N>
std::optional<Enum> enumNamed(std::string_view name, const std::array<const char*, N>& names) {
  for (std::size_t i = 0; i < N; ++i)
    if (name == names[i]) return static_cast<Enum>(i);
  return std::nullopt;
}

template <typename Enum, std::size_t N>
const char* enumName(Enum value, const std::array<const char*, N>& names) {
  const auto i = static_cast<std::size_t>(value);
  return i < N ? names[i] : "?";
}

}  // namespace reachlab::ik
