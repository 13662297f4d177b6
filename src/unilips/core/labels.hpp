#pragma once
// SemanticKITTI label ids: every label inside unilips is one of these. A label word is uint32:
// lower 16 bits the semantic id, upper 16 bits the instance id.
#include <cstdint>
#include <optional>
#include <string_view>
#include <vector>

namespace unilips::core {

namespace label {
inline constexpr uint16_t kUnlabeled = 0, kOutlier = 1, kCar = 10, kBicycle = 11, kBus = 13,
                          kMotorcycle = 15, kOnRails = 16, kTruck = 18, kOtherVehicle = 20,
                          kPerson = 30, kBicyclist = 31, kMotorcyclist = 32, kRoad = 40,
                          kParking = 44, kSidewalk = 48, kOtherGround = 49, kBuilding = 50,
                          kFence = 51, kOtherStructure = 52, kLaneMarking = 60, kVegetation = 70,
                          kTrunk = 71, kTerrain = 72, kPole = 80, kTrafficSign = 81,
                          kOtherObject = 99, kMoving = 251, kMovingCar = 252,
                          kMovingBicyclist = 253, kMovingPerson = 254, kMovingMotorcyclist = 255,
                          kMovingOnRails = 256, kMovingBus = 257, kMovingTruck = 258,
                          kMovingOtherVehicle = 259;
// SemanticKITTI-MOS label files: 9 = static, 251 = moving (kMoving).
inline constexpr uint16_t kMosStatic = 9;
}  // namespace label

inline uint16_t semanticOf(uint32_t word) {
  return static_cast<uint16_t>(word & 0xFFFFu);
}
inline uint16_t instanceOf(uint32_t word) {
  return static_cast<uint16_t>(word >> 16);
}
inline uint32_t makeLabel(uint16_t semantic, uint16_t instance) {
  return (static_cast<uint32_t>(instance) << 16) | semantic;
}

// True for ids of the SemanticKITTI label table (semantic-kitti.yaml `labels`).
bool isKnownLabel(uint16_t id);
// Human-readable class name ("car", "moving-car", ...); "unknown" for other ids.
std::string_view labelName(uint16_t id);
// A SemanticKITTI id from its class name ("car", "moving-car"; "unlabeled" / "unlabelled" = 0)
// or its decimal id ("10"); empty when the text is neither.
std::optional<uint16_t> parseLabel(std::string_view text);
// All known ids in ascending order.
const std::vector<uint16_t>& knownLabels();

// Moving classes 251-259.
inline bool isMoving(uint16_t id) {
  return id >= label::kMoving && id <= label::kMovingOtherVehicle;
}
// "Movable" = vehicles and humans (10-32) and their moving-* ids.
inline bool isMovable(uint16_t id) {
  return (id >= 10 && id <= 32) || (id >= 252 && id <= 259);
}
// Static class -> moving-* id (car -> moving-car); ids without a moving twin are returned as is.
uint16_t toMoving(uint16_t id);
// moving-* id -> static class (moving-car -> car); other ids are returned as is.
uint16_t toStatic(uint16_t id);

}  // namespace unilips::core
