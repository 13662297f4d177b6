#pragma once
// Triangle soup with a semantic label, an instance id and a material per triangle, plus the
// primitive builders the world generator uses. Units: metres; z up.
#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <random>
#include <vector>

namespace unilips::sim {

struct SurfaceTag {
  uint16_t label = 0;     // SemanticKITTI id
  uint16_t instance = 0;  // 0 = none
  uint8_t material = 0;   // index into materials()
};

struct Mesh {
  std::vector<Eigen::Vector3f> vertices;
  std::vector<Eigen::Vector3i> triangles;
  std::vector<SurfaceTag> tags;  // one per triangle

  std::size_t numTriangles() const { return triangles.size(); }
  void append(const Mesh& other);
};

// Quad p0 p1 p2 p3 (counter-clockwise seen from the side it faces) as two triangles.
void addQuad(Mesh& m, const Eigen::Vector3f& p0, const Eigen::Vector3f& p1,
             const Eigen::Vector3f& p2, const Eigen::Vector3f& p3, SurfaceTag tag);
// Box with its bottom face centred at `base`, size (length along the yawed x, width, height).
void addBox(Mesh& m, const Eigen::Vector3f& base, const Eigen::Vector3f& size_lwh, float yaw_rad,
            SurfaceTag tag, bool with_bottom = false);
// Vertical cylinder (n sides) standing on `base`, with a top cap.
void addCylinder(Mesh& m, const Eigen::Vector3f& base, float radius_m, float height_m, int sides,
                 SurfaceTag tag);
// Axis-aligned ground patch [x0,x1]x[y0,y1] at height z, split into cells of about cell_m, each
// vertex lifted by uniform noise in +-bump_m (surfaces are not perfectly flat) and by
// height(x, y) when given (road camber, slopes).
using HeightFn = std::function<float(float x, float y)>;
void addGroundPatch(Mesh& m, float x0, float y0, float x1, float y1, float z, float cell_m,
                    float bump_m, SurfaceTag tag, std::mt19937_64& rng,
                    const HeightFn& height = {});
// Porous foliage: `count` small random triangles ("leaves", edge about leaf_m) inside an
// ellipsoid of the given radii around centre; rays pass through the gaps between them.
void addFoliage(Mesh& m, const Eigen::Vector3f& centre, const Eigen::Vector3f& radii, int count,
                float leaf_m, SurfaceTag tag, std::mt19937_64& rng);

}  // namespace unilips::sim
