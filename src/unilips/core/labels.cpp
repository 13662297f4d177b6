#include "unilips/core/labels.hpp"

#include <algorithm>
#include <array>
#include <utility>

namespace unilips::core {
namespace {

using Entry = std::pair<uint16_t, std::string_view>;
constexpr std::array<Entry, 35> kTable{{
    {0, "unlabeled"},
    {1, "outlier"},
    {10, "car"},
    {11, "bicycle"},
    {13, "bus"},
    {15, "motorcycle"},
    {16, "on-rails"},
    {18, "truck"},
    {20, "other-vehicle"},
    {30, "person"},
    {31, "bicyclist"},
    {32, "motorcyclist"},
    {40, "road"},
    {44, "parking"},
    {48, "sidewalk"},
    {49, "other-ground"},
    {50, "building"},
    {51, "fence"},
    {52, "other-structure"},
    {60, "lane-marking"},
    {70, "vegetation"},
    {71, "trunk"},
    {72, "terrain"},
    {80, "pole"},
    {81, "traffic-sign"},
    {99, "other-object"},
    {251, "moving"},
    {252, "moving-car"},
    {253, "moving-bicyclist"},
    {254, "moving-person"},
    {255, "moving-motorcyclist"},
    {256, "moving-on-rails"},
    {257, "moving-bus"},
    {258, "moving-truck"},
    {259, "moving-other-vehicle"},
}};

constexpr std::array<std::pair<uint16_t, uint16_t>, 8> kStaticToMoving{{
    {10, 252},
    {31, 253},
    {30, 254},
    {32, 255},
    {16, 256},
    {13, 257},
    {18, 258},
    {20, 259},
}};

}  // namespace

bool isKnownLabel(uint16_t id) {
  return std::any_of(kTable.begin(), kTable.end(), [id](const Entry& e) { return e.first == id; });
}

std::string_view labelName(uint16_t id) {
  for (const auto& e : kTable)
    if (e.first == id) return e.second;
  return "unknown";
}

std::optional<uint16_t> parseLabel(std::string_view text) {
  if (text == "unlabeled" || text == "unlabelled") return uint16_t{0};
  for (const auto& e : kTable)
    if (e.second == text) return e.first;
  unsigned long id = 0;
  if (text.empty() || text.size() > 5) return std::nullopt;
  for (char c : text) {
    if (c < '0' || c > '9') return std::nullopt;
    id = id * 10 + static_cast<unsigned long>(c - '0');
  }
  if (id > 0xFFFF || !(id == 0 || isKnownLabel(static_cast<uint16_t>(id)))) return std::nullopt;
  return static_cast<uint16_t>(id);
}

const std::vector<uint16_t>& knownLabels() {
  static const std::vector<uint16_t> ids = [] {
    std::vector<uint16_t> v;
    for (const auto& e : kTable) v.push_back(e.first);
    return v;
  }();
  return ids;
}

uint16_t toMoving(uint16_t id) {
  for (const auto& [s, m] : kStaticToMoving)
    if (s == id) return m;
  return id;
}

uint16_t toStatic(uint16_t id) {
  for (const auto& [s, m] : kStaticToMoving)
    if (m == id) return s;
  return id;
}

}  // namespace unilips::core
