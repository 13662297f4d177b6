#include "unilips/sim/raycaster.hpp"

#include <embree3/rtcore.h>

#include <stdexcept>
#include <vector>

namespace unilips::sim {
namespace {

RTCScene buildMeshScene(RTCDevice device, const Mesh& mesh) {
  RTCScene scene = rtcNewScene(device);
  if (!mesh.triangles.empty()) {
    RTCGeometry geom = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                          RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                          mesh.vertices.size()));
    for (std::size_t i = 0; i < mesh.vertices.size(); ++i)
      for (int k = 0; k < 3; ++k) v[3 * i + k] = mesh.vertices[i][k];
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                                3 * sizeof(unsigned), mesh.triangles.size()));
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
      for (int k = 0; k < 3; ++k) idx[3 * i + k] = static_cast<unsigned>(mesh.triangles[i][k]);
    rtcCommitGeometry(geom);
    rtcAttachGeometry(scene, geom);
    rtcReleaseGeometry(geom);
  }
  rtcCommitScene(scene);
  return scene;
}

void setTransform(RTCGeometry inst, const Eigen::Isometry3f& T) {
  Eigen::Matrix<float, 3, 4> m = T.matrix().topRows<3>();
  rtcSetGeometryTransform(inst, 0, RTC_FORMAT_FLOAT3X4_COLUMN_MAJOR, m.data());
  rtcCommitGeometry(inst);
}

}  // namespace

struct RayCaster::Impl {
  const World& world;
  RTCDevice device = nullptr;
  RTCScene top = nullptr;
  std::vector<RTCScene> prototypes;    // [0] static mesh, then one per moving actor
  std::vector<RTCGeometry> instances;  // same order
  std::vector<const Mesh*> meshes;     // same order
  std::vector<const Actor*> actors;    // same order ([0] = nullptr)
  std::vector<Eigen::Isometry3f> poses;
  std::vector<uint8_t> hidden;  // currently moved out of the world

  explicit Impl(const World& w) : world(w) {
    device = rtcNewDevice(nullptr);
    if (!device) throw std::runtime_error("Embree: cannot create a device");
    top = rtcNewScene(device);
    rtcSetSceneFlags(top, RTC_SCENE_FLAG_DYNAMIC);
    addInstance(&world.static_mesh, nullptr);
    for (const Actor& a : world.actors)
      if (a.moving && !a.mesh.triangles.empty()) addInstance(&a.mesh, &a);
    rtcCommitScene(top);
  }
  ~Impl() {
    rtcReleaseScene(top);
    for (RTCScene s : prototypes) rtcReleaseScene(s);
    rtcReleaseDevice(device);
  }
  void addInstance(const Mesh* mesh, const Actor* actor) {
    RTCScene proto = buildMeshScene(device, *mesh);
    RTCGeometry inst = rtcNewGeometry(device, RTC_GEOMETRY_TYPE_INSTANCE);
    rtcSetGeometryInstancedScene(inst, proto);
    rtcSetGeometryTimeStepCount(inst, 1);
    setTransform(inst, Eigen::Isometry3f::Identity());
    const unsigned id = rtcAttachGeometry(top, inst);
    if (id != instances.size()) throw std::logic_error("Embree: unexpected geometry id");
    prototypes.push_back(proto);
    instances.push_back(inst);
    meshes.push_back(mesh);
    actors.push_back(actor);
    poses.push_back(Eigen::Isometry3f::Identity());
    hidden.push_back(0);
  }
};

RayCaster::RayCaster(const World& world) : impl_(std::make_unique<Impl>(world)) {}
RayCaster::~RayCaster() {
  for (RTCGeometry g : impl_->instances) rtcReleaseGeometry(g);
}

void RayCaster::setTime(double t) {
  setTime(t, Eigen::Vector3d::Zero(), -1.0);
}

void RayCaster::setTime(double t, const Eigen::Vector3d& centre, double radius_m) {
  if (t == time_ && centre == centre_ && radius_m == radius_m_) return;
  time_ = t;
  centre_ = centre;
  radius_m_ = radius_m;
  for (std::size_t i = 1; i < impl_->instances.size(); ++i) {
    const Actor& a = *impl_->actors[i];
    bool hide = !a.trajectory.activeAt(t);
    Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
    if (!hide) {
      pose = a.trajectory.pose(t);
      hide = radius_m >= 0 && (pose.translation() - centre).norm() > radius_m + a.size_lwh.norm();
    }
    if (hide && impl_->hidden[i]) continue;  // already out of the world
    Eigen::Isometry3f T = pose.cast<float>();
    if (hide) T = Eigen::Translation3f(0, 0, -1e5f) * Eigen::Isometry3f::Identity();
    impl_->hidden[i] = hide;
    impl_->poses[i] = T;
    setTransform(impl_->instances[i], T);
  }
  rtcCommitScene(impl_->top);
}

std::optional<Hit> RayCaster::cast(const Eigen::Vector3f& origin, const Eigen::Vector3f& dir,
                                   float min_m, float max_m) const {
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  RTCRayHit rh;
  rh.ray.org_x = origin.x();
  rh.ray.org_y = origin.y();
  rh.ray.org_z = origin.z();
  rh.ray.dir_x = dir.x();
  rh.ray.dir_y = dir.y();
  rh.ray.dir_z = dir.z();
  rh.ray.tnear = min_m;
  rh.ray.tfar = max_m;
  rh.ray.time = 0;
  rh.ray.mask = 0xFFFFFFFFu;
  rh.ray.id = 0;
  rh.ray.flags = 0;
  rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
  rh.hit.instID[0] = RTC_INVALID_GEOMETRY_ID;
  rtcIntersect1(impl_->top, &context, &rh);
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return std::nullopt;
  const unsigned inst = rh.hit.instID[0];
  Hit hit;
  hit.range_m = rh.ray.tfar;
  hit.tag = impl_->meshes[inst]->tags[rh.hit.primID];
  // Embree reports the geometric normal in the instanced object's frame.
  Eigen::Vector3f n(rh.hit.Ng_x, rh.hit.Ng_y, rh.hit.Ng_z);
  n = (impl_->poses[inst].linear() * n).normalized();
  hit.normal = n.dot(dir) > 0 ? -n : n;
  return hit;
}

}  // namespace unilips::sim
