#include "unilips/io/oxts.hpp"

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "unilips/core/se3.hpp"
#include "unilips/io/atomic_file.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/text.hpp"

namespace unilips::io {

namespace {

constexpr double kEarthRadius_m = 6378137.0;

// The 25 floating-point fields in file order; the 5 integer fields follow.
template <typename Rec, typename F>
void forEachDouble(Rec& r, F f) {
  for (auto* p :
       {&r.lat, &r.lon, &r.alt, &r.roll, &r.pitch, &r.yaw,          &r.vn,          &r.ve, &r.vf,
        &r.vl,  &r.vu,  &r.ax,  &r.ay,   &r.az,    &r.af,           &r.al,          &r.au, &r.wx,
        &r.wy,  &r.wz,  &r.wf,  &r.wl,   &r.wu,    &r.pos_accuracy, &r.vel_accuracy}) {
    f(*p);
  }
}

template <typename Rec, typename F>
void forEachInt(Rec& r, F f) {
  for (auto* p : {&r.navstat, &r.numsats, &r.posmode, &r.velmode, &r.orimode}) f(*p);
}

}  // namespace

OxtsRecord readOxtsFile(const std::filesystem::path& path) {
  std::vector<double> v;
  if (!parseNumbers(readFileBytes(path), v)) throw InputError(path, "non-numeric OXTS value");
  if (v.size() != 30) {
    throw InputError(path, "has " + std::to_string(v.size()) + " values, expected 30 (OXTS)");
  }
  OxtsRecord rec;
  std::size_t k = 0;
  forEachDouble(rec, [&](double& x) { x = v[k++]; });
  forEachInt(rec, [&](int& x) { x = static_cast<int>(std::lround(v[k++])); });
  return rec;
}

void writeOxtsFile(const std::filesystem::path& path, const OxtsRecord& rec) {
  std::string text;
  char buf[40];
  forEachDouble(rec, [&](const double& x) {
    std::snprintf(buf, sizeof(buf), "%.17g ", x);
    text += buf;
  });
  forEachInt(rec, [&](const int& x) { text += std::to_string(x) + ' '; });
  text.back() = '\n';
  writeTextAtomic(path, text);
}

std::vector<Eigen::Isometry3d> oxtsPoses(const std::vector<OxtsRecord>& records) {
  std::vector<Eigen::Isometry3d> poses;
  if (records.empty()) return poses;
  constexpr double kDeg = std::numbers::pi / 180.0;
  const double scale = std::cos(records.front().lat * kDeg);
  poses.reserve(records.size());
  for (const OxtsRecord& r : records) {
    const Eigen::Vector3d t(
        scale * kEarthRadius_m * r.lon * kDeg,
        scale * kEarthRadius_m * std::log(std::tan((90.0 + r.lat) * std::numbers::pi / 360.0)),
        r.alt);
    poses.push_back(core::fromRollPitchYaw(r.roll, r.pitch, r.yaw, t));
  }
  return poses;
}

core::ImuSample oxtsToImu(const OxtsRecord& rec, double t) {
  core::ImuSample s;
  s.t = t;
  s.gyro_rad_s = Eigen::Vector3d(rec.wx, rec.wy, rec.wz);
  s.accel_m_s2 = Eigen::Vector3d(rec.ax, rec.ay, rec.az);
  return s;
}

}  // namespace unilips::io
