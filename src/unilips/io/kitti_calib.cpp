#include "unilips/io/kitti_calib.hpp"

#include <fmt/format.h>

#include <Eigen/SVD>
#include <cmath>
#include <sstream>

#include "unilips/io/atomic_file.hpp"
#include "unilips/io/error.hpp"
#include "unilips/io/text.hpp"

namespace unilips::io {

namespace {

Eigen::Matrix<double, 3, 4> matrix3x4(const std::vector<double>& v) {
  Eigen::Matrix<double, 3, 4> m;
  for (int k = 0; k < 12; ++k) m(k / 4, k % 4) = v[k];
  return m;
}

// Nearest rotation (Frobenius norm) to a matrix read with 7 significant digits.
Eigen::Matrix3d nearestRotation(const Eigen::Matrix3d& M) {
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(M, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
  return svd.matrixU() * D * svd.matrixV().transpose();
}

Eigen::Matrix3d rotation(const std::vector<double>& v, std::size_t offset, std::size_t stride) {
  Eigen::Matrix3d R;
  for (std::size_t r = 0; r < 3; ++r) {
    for (std::size_t c = 0; c < 3; ++c) R(r, c) = v[offset + r * stride + c];
  }
  return nearestRotation(R);
}

Eigen::Isometry3d isometryFromRT(const CalibFile& f, const std::string& r_key,
                                 const std::string& t_key) {
  const std::vector<double> R = f.get(r_key, 9);
  const std::vector<double> t = f.get(t_key, 3);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation(R, 0, 3);
  T.translation() = Eigen::Vector3d(t[0], t[1], t[2]);
  return T;
}

}  // namespace

std::vector<double> CalibFile::get(const std::string& key, std::size_t expected_count) const {
  const auto it = numbers.find(key);
  if (it == numbers.end()) {
    throw InputError(path,
                     text.count(key) ? "key " + key + " is not numeric" : "missing key " + key);
  }
  if (it->second.size() != expected_count) {
    throw InputError(path, "key " + key + " has " + std::to_string(it->second.size()) +
                               " values, expected " + std::to_string(expected_count));
  }
  return it->second;
}

CalibFile readCalibFile(const std::filesystem::path& path) {
  CalibFile calib;
  calib.path = path;
  std::istringstream in(readFileBytes(path));
  std::string line;
  std::vector<double> values;
  for (int line_no = 1; std::getline(in, line); ++line_no) {
    if (isBlank(line)) continue;
    const std::size_t colon = line.find(':');
    const std::string key = colon == std::string::npos ? "" : line.substr(0, colon);
    if (key.empty() || key.find_first_of(" \t") != std::string::npos) {
      throw InputError(path, "line " + std::to_string(line_no) + ": expected \"key: values\"");
    }
    const std::string rest = line.substr(colon + 1);
    if (parseNumbers(rest, values)) {
      calib.numbers[key] = values;
    } else {
      calib.text[key] = rest;
    }
  }
  return calib;
}

core::Camera kittiRawCamera(const CalibFile& cam_to_cam, const CalibFile& velo_to_cam,
                            int cam_index) {
  if (cam_index < 0 || cam_index > 3) {
    throw std::invalid_argument("kittiRawCamera: camera index must be 0..3");
  }
  const std::string id = fmt::format("0{}", cam_index);
  core::Camera cam;
  cam.name = "image_" + id;
  cam.P = matrix3x4(cam_to_cam.get("P_rect_" + id, 12));
  const std::vector<double> size = cam_to_cam.get("S_rect_" + id, 2);
  cam.width = static_cast<int>(std::lround(size[0]));
  cam.height = static_cast<int>(std::lround(size[1]));
  const std::vector<double> r_rect = cam_to_cam.get("R_rect_00", 9);
  Eigen::Isometry3d R_rect = Eigen::Isometry3d::Identity();
  R_rect.linear() = rotation(r_rect, 0, 3);
  cam.T_cam_lidar = R_rect * isometryFromRT(velo_to_cam, "R", "T");
  return cam;
}

Eigen::Isometry3d kittiRawTveloImu(const CalibFile& imu_to_velo) {
  return isometryFromRT(imu_to_velo, "R", "T");
}

Eigen::Isometry3d kittiOdometryTcamLidar(const CalibFile& calib_txt) {
  const std::vector<double> v = calib_txt.get("Tr", 12);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation(v, 0, 4);
  T.translation() = Eigen::Vector3d(v[3], v[7], v[11]);
  return T;
}

std::vector<core::Camera> kittiOdometryCameras(const CalibFile& calib_txt, int width, int height) {
  const Eigen::Isometry3d T_cam_lidar = kittiOdometryTcamLidar(calib_txt);
  std::vector<core::Camera> cams;
  for (int i = 0; i < 4; ++i) {
    core::Camera cam;
    cam.name = fmt::format("image_{}", i);
    cam.P = matrix3x4(calib_txt.get(fmt::format("P{}", i), 12));
    cam.T_cam_lidar = T_cam_lidar;
    cam.width = width;
    cam.height = height;
    cams.push_back(cam);
  }
  return cams;
}

}  // namespace unilips::io
