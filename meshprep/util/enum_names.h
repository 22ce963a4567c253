// Enum <-> name through one table a type: to_string, parsing, and the CLI's
// lists of choices all read the same table, so a new value is added once.
//
//   inline constexpr EnumTable<DepthKind, 2> kDepthKindNames{{
//       {DepthKind::LatLong, "latlong"}, {DepthKind::Cubemap, "cubemap"}}};
//   enum_name(kDepthKindNames, k)            -> "latlong"
//   enum_parse(kDepthKindNames, "cubemap", k) -> true, k = Cubemap
//   enum_list(kDepthKindNames)               -> "latlong | cubemap"
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace meshprep {

template <class E, std::size_t N>
using EnumTable = std::array<std::pair<E, const char*>, N>;

/// The name of `e`; "?" for a value the table lacks (never null).
template <class E, std::size_t N>
constexpr const char* enum_name(const EnumTable<E, N>& table, E e) {
  for (const auto& [value, name] : table)
    if (value == e) return name;
  return "?";
}

/// Sets `out` and returns true when `s` is one of the names (exact match);
/// leaves `out` alone and returns false otherwise.
template <class E, std::size_t N>
bool enum_parse(const EnumTable<E, N>& table, std::string_view s, E& out) {
  for (const auto& [value, name] : table)
    if (s == name) {
      out = value;
      return true;
    }
  return false;
}

/// The value named `s`; throws std::invalid_argument("WHAT: 'S' (a | b | ...)")
/// when it is none of them.
template <class E, std::size_t N>
E enum_parse_or_throw(const EnumTable<E, N>& table, std::string_view s, const std::string& what);

/// Every name, in table order (for CLI::IsMember).
template <class E, std::size_t N>
std::vector<std::string> enum_names(const EnumTable<E, N>& table) {
  std::vector<std::string> out;
  for (const auto& entry : table) out.emplace_back(entry.second);
  return out;
}

/// The names joined by `sep`, in table order ("latlong | cubemap").
template <class E, std::size_t N>
std::string enum_list(const EnumTable<E, N>& table, const char* sep = " | ") {
  std::string out;
  for (const auto& entry : table) out += (out.empty() ? "" : sep) + std::string(entry.second);
  return out;
}

template <class E, std::size_t N>
E enum_parse_or_throw(const EnumTable<E, N>& table, std::string_view s, const std::string& what) {
  E e{};
  if (!enum_parse(table, s, e))
    throw std::invalid_argument(what + ": '" + std::string(s) + "' (" + enum_list(table) + ")");
  return e;
}

}  // namespace meshprep
