#pragma once
// Internal to the range images (range_image.cpp): buildRangeImage's per-point arithmetic over
// arrays, in range_image_lanes.cpp, built so that its loops vectorise. The values are those of
// the scalar expressions, to the bit (test: RangeImage.*).
#include <Eigen/Core>
#include <cstddef>
#include <cstdint>

namespace unilips::dynamics::detail {

// For each point p[i], i < n: r_sq[i] = p.squaredNorm() (Eigen's order of operations), el[i]
// its elevation (fastAtan2(z, sqrt(x^2 + y^2))) and col[i] its column among `cols` of res_rad
// (as RangeImage::at() finds it).
void scanAngles(const Eigen::Vector3f* p, std::size_t n, float res_rad, int cols, float* r_sq,
                float* el, int32_t* col);

// row[i] = min(rows - 1, int((el[i] - el_min_rad) / res_rad)) for the elevations at or above
// el_min_rad; 0 for the others (NaN included).
void rowsOf(const float* el, std::size_t n, float el_min_rad, float res_rad, int rows,
            int32_t* row);

}  // namespace unilips::dynamics::detail
