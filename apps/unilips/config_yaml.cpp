#include "config_yaml.hpp"

#include <yaml-cpp/yaml.h>

#include <functional>
#include <map>

#include "unilips/io/error.hpp"

namespace unilips::app {

void loadSimConfig(const std::filesystem::path& file, sim::SimConfig& c) {
  if (!std::filesystem::exists(file)) throw io::InputError(file, "no such file");
  YAML::Node root;
  try {
    root = YAML::LoadFile(file.string());
  } catch (const YAML::Exception& e) {
    throw io::InputError(file, std::string("malformed YAML: ") + e.what());
  }
  const YAML::Node node = root["simulate"];
  if (!node) return;
  if (!node.IsMap()) throw io::InputError(file, "'simulate' must be a map");
  std::string scene;
  using Setter = std::function<void(const YAML::Node&)>;
  const std::map<std::string, Setter> keys = {
      {"scene", [&](const YAML::Node& n) { c.world.scene = sim::parseScene(n.as<std::string>()); }},
      {"frames", [&](const YAML::Node& n) { c.frames = n.as<int>(); }},
      {"seed", [&](const YAML::Node& n) { c.world.seed = n.as<uint64_t>(); }},
      {"lidar", [&](const YAML::Node& n) { c.lidar = n.as<std::string>(); }},
      {"loop", [&](const YAML::Node& n) { c.world.loop = n.as<bool>(); }},
      {"ego_speed_m_s", [&](const YAML::Node& n) { c.world.ego_speed_m_s = n.as<double>(); }},
      {"ego_max_lateral_accel_m_s2",
       [&](const YAML::Node& n) { c.world.ego_max_lateral_accel_m_s2 = n.as<double>(); }},
      {"traffic_density", [&](const YAML::Node& n) { c.world.traffic_density = n.as<double>(); }},
      {"block_m", [&](const YAML::Node& n) { c.world.block_m = n.as<double>(); }},
      {"camera", [&](const YAML::Node& n) { c.camera = n.as<bool>(); }},
      {"camera_lag_s", [&](const YAML::Node& n) { c.camera_lag_s = n.as<double>(); }},
      {"calib_error_deg", [&](const YAML::Node& n) { c.calib_error_deg = n.as<double>(); }},
      {"calib_error_m", [&](const YAML::Node& n) { c.calib_error_m = n.as<double>(); }},
      {"segmenter_strength", [&](const YAML::Node& n) { c.segmenter.strength = n.as<double>(); }},
      {"imu",
       [&](const YAML::Node& n) {
         const std::map<std::string, double*> f = {{"rate_hz", &c.imu.rate_hz},
                                                   {"accel_noise_m_s2", &c.imu.accel_noise_m_s2},
                                                   {"gyro_noise_rad_s", &c.imu.gyro_noise_rad_s},
                                                   {"accel_bias_m_s2", &c.imu.accel_bias_m_s2},
                                                   {"gyro_bias_rad_s", &c.imu.gyro_bias_rad_s},
                                                   {"accel_bias_walk", &c.imu.accel_bias_walk},
                                                   {"gyro_bias_walk", &c.imu.gyro_bias_walk}};
         for (const auto& kv : n) {
           const auto key = kv.first.as<std::string>();
           if (!f.count(key)) throw io::InputError(file, "unknown key simulate.imu." + key);
           *f.at(key) = kv.second.as<double>();
         }
       }},
  };
  for (const auto& kv : node) {
    const auto key = kv.first.as<std::string>();
    const auto it = keys.find(key);
    if (it == keys.end()) throw io::InputError(file, "unknown key simulate." + key);
    try {
      it->second(kv.second);
    } catch (const YAML::Exception& e) {
      throw io::InputError(file, "simulate." + key + ": wrong type (" + e.what() + ")");
    } catch (const std::invalid_argument& e) {
      throw io::InputError(file, "simulate." + key + ": " + e.what());
    }
  }
  if (c.frames <= 0) throw io::InputError(file, "simulate.frames must be positive");
}

}  // namespace unilips::app
