#include "unilips/sim/mesh.hpp"

#include <cmath>

namespace unilips::sim {

void Mesh::append(const Mesh& other) {
  const int offset = static_cast<int>(vertices.size());
  vertices.insert(vertices.end(), other.vertices.begin(), other.vertices.end());
  for (const auto& t : other.triangles) triangles.push_back(t + Eigen::Vector3i::Constant(offset));
  tags.insert(tags.end(), other.tags.begin(), other.tags.end());
}

void addQuad(Mesh& m, const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
             const Eigen::Vector3f& p2, const Eigen::Vector3f& p3, SurfaceTag tag) {
  const int i = static_cast<int>(m.vertices.size());
  m.vertices.insert(m.vertices.end(), {p0, p1, p2, p3});
  m.triangles.emplace_back(i, i + 1, i + 2);
  m.triangles.emplace_back(i, i + 2, i + 3);
  m.tags.insert(m.tags.end(), {tag, tag});
}

void addBox(Mesh& m, const Eigen::Vector3f& base, const Eigen::Vector3f& size_lwh, float yaw_rad,
            SurfaceTag tag, bool with_bottom) {
  const float c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  const float hl = size_lwh.x() / 2, hw = size_lwh.y() / 2, h = size_lwh.z();
  auto corner = [&](float lx, float ly, float z) {
    return Eigen::Vector3f(base.x() + c * lx - s * ly, base.y() + s * lx + c * ly, base.z() + z);
  };
  const Eigen::Vector3f b0 = corner(-hl, -hw, 0), b1 = corner(hl, -hw, 0), b2 = corner(hl, hw, 0),
                        b3 = corner(-hl, hw, 0);
  const Eigen::Vector3f t0 = corner(-hl, -hw, h), t1 = corner(hl, -hw, h), t2 = corner(hl, hw, h),
                        t3 = corner(-hl, hw, h);
  addQuad(m, b0, b1, t1, t0, tag);
  addQuad(m, b1, b2, t2, t1, tag);
  addQuad(m, b2, b3, t3, t2, tag);
  addQuad(m, b3, b0, t0, t3, tag);
  addQuad(m, t0, t1, t2, t3, tag);
  if (with_bottom) addQuad(m, b0, b3, b2, b1, tag);
}

void addCylinder(Mesh& m, const Eigen::Vector3f& base, float radius_m, float height_m, int sides,
                 SurfaceTag tag) {
  const int top_centre = static_cast<int>(m.vertices.size());
  m.vertices.push_back(base + Eigen::Vector3f(0, 0, height_m));
  const int first = static_cast<int>(m.vertices.size());
  for (int k = 0; k < sides; ++k) {
    const float a = 2.f * static_cast<float>(M_PI) * k / sides;
    const Eigen::Vector3f d(radius_m * std::cos(a), radius_m * std::sin(a), 0);
    m.vertices.push_back(base + d);
    m.vertices.push_back(base + d + Eigen::Vector3f(0, 0, height_m));
  }
  for (int k = 0; k < sides; ++k) {
    const int b0 = first + 2 * k, t0 = b0 + 1;
    const int b1 = first + 2 * ((k + 1) % sides), t1 = b1 + 1;
    m.triangles.emplace_back(b0, b1, t1);
    m.triangles.emplace_back(b0, t1, t0);
    m.triangles.emplace_back(top_centre, t0, t1);
    m.tags.insert(m.tags.end(), {tag, tag, tag});
  }
}

void addGroundPatch(Mesh& m, float x0, float y0, float x1, float y1, float z, float cell_m,
                    float bump_m, SurfaceTag tag, std::mt19937_64& rng, const HeightFn& height) {
  const int nx = std::max(1, static_cast<int>(std::ceil((x1 - x0) / cell_m)));
  const int ny = std::max(1, static_cast<int>(std::ceil((y1 - y0) / cell_m)));
  std::uniform_real_distribution<float> bump(-bump_m, bump_m);
  const int first = static_cast<int>(m.vertices.size());
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      // Border vertices stay at z so neighbouring patches and curbs meet without gaps.
      const bool border = i == 0 || j == 0 || i == nx || j == ny;
      const float x = x0 + (x1 - x0) * i / nx, y = y0 + (y1 - y0) * j / ny;
      m.vertices.emplace_back(x, y, z + (height ? height(x, y) : 0.f) + (border ? 0.f : bump(rng)));
    }
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const int a = first + j * (nx + 1) + i, b = a + 1, c = a + nx + 2, d = a + nx + 1;
      m.triangles.emplace_back(a, b, c);
      m.triangles.emplace_back(a, c, d);
      m.tags.insert(m.tags.end(), {tag, tag});
    }
}

void addFoliage(Mesh& m, const Eigen::Vector3f& centre, const Eigen::Vector3f& radii, int count,
                float leaf_m, SurfaceTag tag, std::mt19937_64& rng) {
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  for (int k = 0; k < count; ++k) {
    Eigen::Vector3f p;
    do p = Eigen::Vector3f(u(rng), u(rng), u(rng));
    while (p.squaredNorm() > 1.f);
    const Eigen::Vector3f c = centre + p.cwiseProduct(radii);
    const Eigen::Vector3f e1 = Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized() * leaf_m;
    const Eigen::Vector3f e2 = Eigen::Vector3f(u(rng), u(rng), u(rng)).normalized() * leaf_m;
    const int i = static_cast<int>(m.vertices.size());
    m.vertices.insert(m.vertices.end(), {c, c + e1, c + e2});
    m.triangles.emplace_back(i, i + 1, i + 2);
    m.tags.push_back(tag);
  }
}

}  // namespace unilips::sim
