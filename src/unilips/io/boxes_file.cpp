#include "unilips/io/boxes_file.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdlib>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>
#include <stdexcept>

#include "unilips/core/labels.hpp"
#include "unilips/io/atomic_file.hpp"
#include "unilips/io/error.hpp"

namespace unilips::io {
namespace {

using core::Box3;
namespace label = core::label;

constexpr const char* kHeader =
    "# track_id class moving x y z length width height yaw vx vy vz num_points score"
    "  (m, rad, m/s)\n";

std::vector<std::string> splitWords(const std::string& line) {
  std::istringstream in(line);
  std::vector<std::string> words;
  for (std::string w; in >> w;) words.push_back(w);
  return words;
}

// A finite number filling the whole word.
bool parseDouble(const std::string& word, double& out) {
  char* end = nullptr;
  out = std::strtod(word.c_str(), &end);
  return end != word.c_str() && *end == '\0' && std::isfinite(out);
}

bool parseInt(const std::string& word, long& out) {
  char* end = nullptr;
  out = std::strtol(word.c_str(), &end, 10);
  return end != word.c_str() && *end == '\0' && out >= -2147483647L && out <= 2147483647L;
}

Box3 parseBoxLine(const std::filesystem::path& path, int line_no, const std::string& line) {
  const auto err = [&](const std::string& problem) {
    return InputError(path,
                      "line " + std::to_string(line_no) + ": " + problem + " in \"" + line + "\"");
  };
  const std::vector<std::string> w = splitWords(line);
  if (w.size() != 14 && w.size() != 15)
    throw err(
        "expected 14 or 15 columns (track_id class moving x y z l w h yaw vx vy vz num_points "
        "[score]), got " +
        std::to_string(w.size()));
  Box3 b;
  long v = 0;
  if (!parseInt(w[0], v)) throw err("track_id \"" + w[0] + "\" is not an integer");
  b.track_id = static_cast<int>(v);
  const std::optional<uint16_t> cls = core::parseLabel(w[1]);
  if (!cls) throw err("unknown class \"" + w[1] + "\"");
  b.label = core::toStatic(*cls);
  if (w[2] != "0" && w[2] != "1") throw err("moving flag \"" + w[2] + "\" is not 0 or 1");
  b.moving = w[2] == "1" || core::isMoving(*cls);
  double x[10];
  for (int k = 0; k < 10; ++k) {
    if (!parseDouble(w[3 + k], x[k])) throw err("\"" + w[3 + k] + "\" is not a finite number");
  }
  b.centre = Eigen::Vector3d(x[0], x[1], x[2]);
  b.size_lwh = Eigen::Vector3d(x[3], x[4], x[5]);
  if ((b.size_lwh.array() < 0).any()) throw err("negative box size");
  b.yaw = x[6];
  b.velocity_xy = Eigen::Vector2d(x[7], x[8]);
  if (!parseInt(w[13], v) || v < 0) throw err("num_points \"" + w[13] + "\" is not a count");
  b.num_points = static_cast<int>(v);
  if (w.size() == 15 && !parseDouble(w[14], b.score))
    throw err("score \"" + w[14] + "\" is not a finite number");
  return b;
}

// nuScenes class, "vehicle" / "pedestrian" / "cycle" attribute family and rider flag.
struct NuscClass {
  const char* name;
  const char* family;
};

NuscClass nuscClassOf(uint16_t label) {
  switch (core::toStatic(label)) {
    case label::kCar:
      return {"car", "vehicle"};
    case label::kTruck:
      return {"truck", "vehicle"};
    case label::kBus:
      return {"bus", "vehicle"};
    case label::kOtherVehicle:
      return {"trailer", "vehicle"};
    case label::kPerson:
      return {"pedestrian", "pedestrian"};
    case label::kBicyclist:
    case label::kBicycle:
      return {"bicycle", "cycle"};
    case label::kMotorcyclist:
    case label::kMotorcycle:
      return {"motorcycle", "cycle"};
    default:
      return {"", ""};
  }
}

std::string attributeOf(const NuscClass& c, bool moving) {
  const std::string family = c.family;
  if (family == "vehicle") return moving ? "vehicle.moving" : "vehicle.parked";
  if (family == "pedestrian") return moving ? "pedestrian.moving" : "pedestrian.standing";
  return moving ? "cycle.with_rider" : "cycle.without_rider";
}

nlohmann::json boxJson(const std::string& frame, const Box3& b) {
  const NuscClass c = nuscClassOf(b.label);
  if (c.name[0] == '\0')
    throw std::invalid_argument("writeNuscenesJson: class " +
                                std::string(core::labelName(b.label)) + " has no nuScenes name");
  const bool moving = b.moving || core::isMoving(b.label);
  nlohmann::json j;
  j["sample_token"] = frame;
  j["translation"] = {b.centre.x(), b.centre.y(), b.centre.z()};
  j["size"] = {b.size_lwh.y(), b.size_lwh.x(), b.size_lwh.z()};
  j["rotation"] = {std::cos(b.yaw / 2), 0.0, 0.0, std::sin(b.yaw / 2)};
  j["velocity"] = {b.velocity_xy.x(), b.velocity_xy.y()};
  j["detection_name"] = c.name;
  j["detection_score"] = b.score;
  j["attribute_name"] = attributeOf(c, moving);
  j["tracking_id"] = std::to_string(b.track_id);
  j["tracking_name"] = c.name;
  j["tracking_score"] = b.score;
  return j;
}

// Reads one box of the results; err(problem) is the InputError to throw.
template <typename Err>
Box3 parseBoxJson(const nlohmann::json& j, const Err& err) {
  if (!j.is_object()) throw err("is not an object");
  const auto numbers = [&](const char* key, std::size_t n) {
    std::vector<double> v;
    const auto it = j.find(key);
    if (it == j.end() || !it->is_array() || it->size() != n)
      throw err(std::string("\"") + key + "\" is not an array of " + std::to_string(n) +
                " numbers");
    for (const auto& e : *it) {
      if (!e.is_number() || !std::isfinite(e.get<double>()))
        throw err(std::string("\"") + key + "\" holds a non-finite or non-numeric value");
      v.push_back(e.get<double>());
    }
    return v;
  };
  const auto text = [&](const char* key, bool required) {
    const auto it = j.find(key);
    if (it == j.end() && !required) return std::string();
    if (it == j.end() || !it->is_string())
      throw err(std::string("\"") + key + "\" is not a string");
    return it->get<std::string>();
  };
  Box3 b;
  const std::vector<double> t = numbers("translation", 3), s = numbers("size", 3),
                            q = numbers("rotation", 4), v = numbers("velocity", 2);
  if (s[0] < 0 || s[1] < 0 || s[2] < 0) throw err("negative size");
  b.centre = Eigen::Vector3d(t[0], t[1], t[2]);
  b.size_lwh = Eigen::Vector3d(s[1], s[0], s[2]);
  // Heading of the rotated x axis (the devkit's quaternion_yaw), for any unit quaternion.
  b.yaw = std::atan2(2 * (q[0] * q[3] + q[1] * q[2]), 1 - 2 * (q[2] * q[2] + q[3] * q[3]));
  b.velocity_xy = Eigen::Vector2d(v[0], v[1]);
  const auto score = j.find("detection_score");
  if (score == j.end() || !score->is_number() || !std::isfinite(score->get<double>()))
    throw err("\"detection_score\" is not a finite number");
  b.score = score->get<double>();
  const std::string name = text("detection_name", true), attr = text("attribute_name", false);
  const bool rider = attr == "cycle.with_rider";
  if (name == "car")
    b.label = label::kCar;
  else if (name == "truck")
    b.label = label::kTruck;
  else if (name == "bus")
    b.label = label::kBus;
  else if (name == "trailer")
    b.label = label::kOtherVehicle;
  else if (name == "pedestrian")
    b.label = label::kPerson;
  else if (name == "bicycle")
    b.label = rider ? label::kBicyclist : label::kBicycle;
  else if (name == "motorcycle")
    b.label = rider ? label::kMotorcyclist : label::kMotorcycle;
  else
    throw err("unknown detection_name \"" + name + "\"");
  b.moving = attr == "vehicle.moving" || attr == "pedestrian.moving" || rider;
  const auto id = j.find("tracking_id");
  long tid = 0;
  if (id != j.end() && id->is_string() && parseInt(id->get<std::string>(), tid))
    b.track_id = static_cast<int>(tid);
  else if (id != j.end() && id->is_number_integer())
    b.track_id = id->get<int>();
  b.num_points = 0;
  return b;
}

}  // namespace

std::vector<core::Box3> readFrameBoxes(const std::filesystem::path& path) {
  std::istringstream in(readFileBytes(path));
  std::vector<Box3> boxes;
  std::string line;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    const std::size_t first = line.find_first_not_of(" \t\r\n");
    if (first == std::string::npos || line[first] == '#') continue;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    boxes.push_back(parseBoxLine(path, line_no, line));
  }
  return boxes;
}

void writeFrameBoxes(const std::filesystem::path& path, const std::vector<core::Box3>& boxes) {
  std::string s = kHeader;
  for (const Box3& b : boxes) {
    s += fmt::format("{} {} {} {} {} {} {} {} {} {} {} {} 0 {} {}\n", b.track_id,
                     core::labelName(core::toStatic(b.label)),
                     b.moving || core::isMoving(b.label) ? 1 : 0, b.centre.x(), b.centre.y(),
                     b.centre.z(), b.size_lwh.x(), b.size_lwh.y(), b.size_lwh.z(), b.yaw,
                     b.velocity_xy.x(), b.velocity_xy.y(), b.num_points, b.score);
  }
  writeTextAtomic(path, s);
}

std::string nuscenesName(uint16_t label) {
  return nuscClassOf(label).name;
}

void writeNuscenesJson(const std::filesystem::path& path,
                       const std::vector<std::string>& frame_names,
                       const std::vector<std::vector<core::Box3>>& boxes_world,
                       const std::string& description) {
  if (frame_names.size() != boxes_world.size())
    throw std::invalid_argument("writeNuscenesJson: " + std::to_string(frame_names.size()) +
                                " frame names for " + std::to_string(boxes_world.size()) +
                                " frames of boxes");
  nlohmann::json results = nlohmann::json::object();
  for (std::size_t i = 0; i < frame_names.size(); ++i) {
    if (results.contains(frame_names[i]))
      throw std::invalid_argument("writeNuscenesJson: frame name \"" + frame_names[i] +
                                  "\" repeats");
    nlohmann::json list = nlohmann::json::array();
    for (const Box3& b : boxes_world[i]) list.push_back(boxJson(frame_names[i], b));
    results[frame_names[i]] = std::move(list);
  }
  nlohmann::json meta = {{"use_lidar", true},     {"use_camera", false},
                         {"use_radar", false},    {"use_map", false},
                         {"use_external", false}, {"description", description}};
  const nlohmann::json doc = {{"meta", meta}, {"results", results}};
  writeTextAtomic(path, doc.dump(1) + "\n");
}

std::map<std::string, std::vector<core::Box3>> readNuscenesJson(const std::filesystem::path& path) {
  const std::string bytes = readFileBytes(path);
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(bytes);
  } catch (const nlohmann::json::exception& e) {  // syntax errors, number overflow (1e999)
    throw InputError(path, std::string("malformed JSON: ") + e.what());
  }
  if (!doc.is_object() || !doc.contains("results") || !doc["results"].is_object())
    throw InputError(path, "no \"results\" object");
  std::map<std::string, std::vector<Box3>> out;
  for (const auto& [frame, list] : doc["results"].items()) {
    if (!list.is_array()) throw InputError(path, "results[\"" + frame + "\"] is not an array");
    std::vector<Box3>& boxes = out[frame];
    for (std::size_t i = 0; i < list.size(); ++i) {
      const auto err = [&](const std::string& problem) {
        return InputError(path,
                          "results[\"" + frame + "\"][" + std::to_string(i) + "]: " + problem);
      };
      boxes.push_back(parseBoxJson(list[i], err));
    }
  }
  return out;
}

}  // namespace unilips::io
