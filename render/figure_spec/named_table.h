// A table of (id, name) rows, each name spelled once, and its three look-ups:
// the name of an id, the id of a name, every name in the table's order.
//
//   enum class Shape { kDot, kBar };
//   constexpr std::array<atlas::NamedEntry<Shape>, 2> kShapes{{{Shape::kDot, "dot"},
//                                                             {Shape::kBar, "bar"}}};
//   std::string_view name = atlas::NameIn(kShapes, Shape::kBar);  // "bar"
//   std::optional<Shape> shape = atlas::IdIn(kShapes, "dot");     // Shape::kDot
#ifndef ATLAS_FIGURE_SPEC_NAMED_TABLE_H_
#define ATLAS_FIGURE_SPEC_NAMED_TABLE_H_

#include <array>
#include <cstddef>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace atlas {

template <typename Id>
struct NamedEntry {
  Id id;
  std::string_view name;
};

// The name of `id`; "?" for an id the table lacks.
template <typename Id, std::size_t N>
constexpr std::string_view NameIn(const std::array<NamedEntry<Id>, N>& table, Id id) {
  for (const NamedEntry<Id>& entry : table) {
    if (entry.id == id) return entry.name;
  }
  return "?";
}

// The id named exactly `name` (case-sensitive), or nothing.
template <typename Id, std::size_t N>
constexpr std::optional<Id> IdIn(const std::array<NamedEntry<Id>, N>& table,
                                 std::string_view name) {
  for (const NamedEntry<Id>& entry : table) {
    if (entry.name == name) return entry.id;
  }
  return std::nullopt;
}

template <typename Id, std::size_t N>
std::vector<std::string> NamesIn(const std::array<NamedEntry<Id>, N>& table) {
  std::vector<std::string> names;
  for (const NamedEntry<Id>& entry : table) names.emplace_back(entry.name);
  return names;
}

}  // namespace atlas

#endif  // ATLAS_FIGURE_SPEC_NAMED_TABLE_H_
