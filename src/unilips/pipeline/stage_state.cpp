#include "unilips/pipeline/stage_state.hpp"

#include <cstdio>
#include <cstring>
#include <stdexcept>
#include <type_traits>

#include "unilips/io/atomic_file.hpp"
#include "unilips/io/error.hpp"

namespace unilips::pipeline {
namespace fs = std::filesystem;
namespace {

constexpr char kMagic[] = "unilips-state";
constexpr uint32_t kFormatVersion = 1;

// Plain-data values and vectors of them, as their bytes (the file is read back by the same build
// on the same machine; the key includes the unilips state version). Written and read through the
// file a piece at a time: a checkpoint of a long log (hundreds of MB) is never assembled in memory.
class Writer {
 public:
  explicit Writer(const fs::path& path) : out_(path) {}
  template <class T>
  void pod(const T& v) {
    static_assert(std::is_standard_layout_v<T>);
    out_.write(&v, sizeof(T));
  }
  template <class T>
  void vec(const std::vector<T>& v) {
    static_assert(std::is_standard_layout_v<T>);
    pod<uint64_t>(v.size());
    out_.write(v.data(), v.size() * sizeof(T));
  }
  template <class T>
  void vecs(const std::vector<std::vector<T>>& v) {
    pod<uint64_t>(v.size());
    for (const auto& x : v) vec(x);
  }
  void flags(const core::ScanFlags& v) {  // as vecs() of the bytes, one scan at a time
    pod<uint64_t>(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) vec(v[i]);
  }
  template <class T>
  void values(const ScanValues<T>& v) {  // as vecs(), read back one scan at a time
    pod<uint64_t>(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) vec(v.get(i));
  }
  void str(const std::string& s) {
    pod<uint64_t>(s.size());
    out_.write(s.data(), s.size());
  }
  void poses(const std::vector<Eigen::Isometry3d>& v) {
    pod<uint64_t>(v.size());
    for (const auto& T : v) pod(T.matrix());
  }
  void commit() { out_.commit(); }

 private:
  io::AtomicFileWriter out_;
};

class Reader {
 public:
  explicit Reader(const fs::path& path) : left_(fs::file_size(path)) {  // throws on a folder
    file_ = std::fopen(path.c_str(), "rb");
    if (!file_) throw std::runtime_error("cannot open");
  }
  ~Reader() { std::fclose(file_); }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;
  template <class T>
  void pod(T& v) {
    take(&v, sizeof(T));
  }
  template <class T>
  T pod() {
    T v{};
    pod(v);
    return v;
  }
  template <class T>
  void vec(std::vector<T>& v) {
    const auto n = count(sizeof(T));
    v.resize(n);
    take(v.data(), n * sizeof(T));
  }
  template <class T>
  void vecs(std::vector<std::vector<T>>& v) {
    v.resize(count(sizeof(uint64_t)));
    for (auto& x : v) vec(x);
  }
  void flags(core::ScanFlags& v) {  // written by Writer::flags (or vecs of the bytes)
    v = core::ScanFlags(count(sizeof(uint64_t)));
    std::vector<uint8_t> x;
    for (std::size_t i = 0; i < v.size(); ++i) {
      vec(x);
      v.set(i, x);
    }
  }
  template <class T>
  void values(ScanValues<T>& v) {  // into v as it is (in memory or on disk), one scan at a time
    v.resize(count(sizeof(uint64_t)));
    std::vector<T> x;
    for (std::size_t i = 0; i < v.size(); ++i) {
      vec(x);
      v.set(i, std::move(x));
    }
  }
  void str(std::string& s) {
    s.resize(count(1));
    take(s.data(), s.size());
  }
  void poses(std::vector<Eigen::Isometry3d>& v) {
    v.resize(count(sizeof(Eigen::Matrix4d)));
    for (auto& T : v) pod(T.matrix());
  }
  bool atEnd() const { return left_ == 0; }

 private:
  // A count read from the file, checked against what is left of it (a corrupt count must not
  // allocate more than the file could hold).
  std::size_t count(std::size_t element_bytes) {
    const auto n = pod<uint64_t>();
    if (element_bytes > 0 && n > left_ / element_bytes) throw std::runtime_error("truncated");
    return n;
  }
  void take(void* dst, std::size_t bytes) {
    if (bytes > left_) throw std::runtime_error("truncated");
    if (bytes && std::fread(dst, 1, bytes, file_) != bytes) throw std::runtime_error("truncated");
    left_ -= bytes;
  }
  uint64_t left_ = 0;
  std::FILE* file_ = nullptr;
};

void writeStamp(Writer& w, const StageStamp& s) {
  w.str(kMagic);
  w.pod(kFormatVersion);
  w.pod(s.key);
  w.pod<uint64_t>(s.metrics.size());
  for (const auto& [k, v] : s.metrics) {
    w.str(k);
    w.pod(v);
  }
  w.str(s.log);
}

// Opens the file and reads its stamp; nullopt when absent, of another format or another key.
// `payload` reads the rest; any truncation makes the whole file count as absent.
template <class F>
std::optional<StageStamp> load(const fs::path& path, uint64_t key, F&& payload) {
  if (!fs::exists(path)) return std::nullopt;
  try {
    Reader r(path);
    StageStamp s;
    std::string magic;
    r.str(magic);
    if (magic != kMagic || r.pod<uint32_t>() != kFormatVersion) return std::nullopt;
    r.pod(s.key);
    if (s.key != key) return std::nullopt;
    const auto n = r.pod<uint64_t>();
    for (uint64_t i = 0; i < n; ++i) {
      std::string k;
      r.str(k);
      r.pod(s.metrics[k]);
    }
    r.str(s.log);
    payload(r);
    if (!r.atEnd()) return std::nullopt;
    return s;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

void writeBoxes(Writer& w, const std::vector<std::vector<core::Box3>>& v) {
  w.pod<uint64_t>(v.size());
  for (const auto& frame : v) w.vec(frame);
}
void readBoxes(Reader& r, std::vector<std::vector<core::Box3>>& v) {
  v.resize(r.pod<uint64_t>());
  for (auto& frame : v) r.vec(frame);
}

}  // namespace

uint64_t stableHash(const std::string& text) {
  uint64_t h = 14695981039346656037ull;
  for (const unsigned char c : text) h = (h ^ c) * 1099511628211ull;
  return h;
}

void saveLidarState(const fs::path& path, const StageStamp& stamp, const LidarBranchResult& r) {
  Writer w(path);
  writeStamp(w, stamp);
  w.poses(r.poses);
  w.flags(r.moving);
  w.pod(r.frames_with_imu);
  w.pod(r.odometry_s);
  w.pod(r.mos_s);
  w.commit();
}

std::optional<StageStamp> loadLidarState(const fs::path& path, uint64_t key, LidarBranchResult& r) {
  return load(path, key, [&](Reader& in) {
    in.poses(r.poses);
    in.flags(r.moving);
    in.pod(r.frames_with_imu);
    in.pod(r.odometry_s);
    in.pod(r.mos_s);
  });
}

void saveMappingState(const fs::path& path, const StageStamp& stamp, const MappingStageResult& r) {
  Writer w(path);
  writeStamp(w, stamp);
  w.poses(r.refined.T_world_scan);
  w.vec(r.refined.keyframes);
  w.vec(r.refined.loops);
  w.pod(r.refined.inertial_edges);
  w.vec(r.map.points);
  w.vec(r.map.observations);
  w.pod(r.has_map_scores);
  w.pod(r.map_scores);
  w.pod(r.parked_kept_pct);
  w.pod(r.cleaned);
  w.pod(r.mapping_s);
  w.pod(r.map_s);
  w.commit();
}

std::optional<StageStamp> loadMappingState(const fs::path& path, uint64_t key,
                                           MappingStageResult& r) {
  return load(path, key, [&](Reader& in) {
    in.poses(r.refined.T_world_scan);
    in.vec(r.refined.keyframes);
    in.vec(r.refined.loops);
    in.pod(r.refined.inertial_edges);
    in.vec(r.map.points);
    in.vec(r.map.observations);
    in.pod(r.has_map_scores);
    in.pod(r.map_scores);
    in.pod(r.parked_kept_pct);
    in.pod(r.cleaned);
    in.pod(r.mapping_s);
    in.pod(r.map_s);
  });
}

void saveImageState(const fs::path& path, const StageStamp& stamp, const ImageStageResult& r) {
  Writer w(path);
  writeStamp(w, stamp);
  w.pod(r.ran);
  w.str(r.source);
  w.values(r.lifted);
  w.values(r.in_view);
  w.pod(r.points_inside);
  w.pod(r.points_occluded);
  w.pod(r.points_labelled);
  w.pod(r.frames_without_maps);
  w.pod(r.has_scores);
  w.pod(r.lifting_s);
  w.commit();
}

std::optional<StageStamp> loadImageState(const fs::path& path, uint64_t key, ImageStageResult& r,
                                         const fs::path& work_dir) {
  if (!work_dir.empty()) {
    r.lifted = ScanValues<uint16_t>::onDisk(work_dir, "lifted_labels");
    r.in_view = ScanValues<uint8_t>::onDisk(work_dir, "lifted_in_view");
  }
  return load(path, key, [&](Reader& in) {
    in.pod(r.ran);
    in.str(r.source);
    in.values(r.lifted);
    in.values(r.in_view);
    in.pod(r.points_inside);
    in.pod(r.points_occluded);
    in.pod(r.points_labelled);
    in.pod(r.frames_without_maps);
    in.pod(r.has_scores);
    in.pod(r.lifting_s);
  });
}

void saveFusionState(const fs::path& path, const StageStamp& stamp, const FusionStageResult& r) {
  Writer w(path);
  writeStamp(w, stamp);
  w.pod(r.has_semantics);
  w.vec(r.map_labels);
  w.vec(r.static_probability);
  w.vec(r.in_refined);
  w.values(r.labels);
  w.values(r.moving);
  w.pod(r.has_scores);
  w.pod(r.has_map_scores);
  w.pod(r.map_scores);
  w.pod(r.parked_kept_pct);
  w.pod(r.refined_points);
  w.pod(r.dropped_short_lived);
  for (const double t : {r.accumulate_s, r.propagate_s, r.iwu_s, r.outputs_s}) w.pod(t);
  w.commit();
}

std::optional<StageStamp> loadFusionState(const fs::path& path, uint64_t key, FusionStageResult& r,
                                          const fs::path& work_dir) {
  if (!work_dir.empty()) {
    r.labels = ScanValues<uint16_t>::onDisk(work_dir, "fusion_labels");
    r.moving = ScanValues<uint8_t>::onDisk(work_dir, "fusion_moving");
  }
  return load(path, key, [&](Reader& in) {
    in.pod(r.has_semantics);
    in.vec(r.map_labels);
    in.vec(r.static_probability);
    in.vec(r.in_refined);
    in.values(r.labels);
    in.values(r.moving);
    in.pod(r.has_scores);
    in.pod(r.has_map_scores);
    in.pod(r.map_scores);
    in.pod(r.parked_kept_pct);
    in.pod(r.refined_points);
    in.pod(r.dropped_short_lived);
    for (double* t : {&r.accumulate_s, &r.propagate_s, &r.iwu_s, &r.outputs_s}) in.pod(*t);
  });
}

void saveBoxesState(const fs::path& path, const StageStamp& stamp, const BoxesStageResult& r) {
  Writer w(path);
  writeStamp(w, stamp);
  w.pod(r.ran);
  w.pod<uint64_t>(r.tracks.size());
  for (const auto& t : r.tracks) {
    w.pod(t.id);
    w.pod(t.label);
    w.pod<uint64_t>(t.states.size());
    for (const auto& s : t.states) {
      w.pod(s.frame);
      w.pod(s.time_s);
      w.pod(s.box);
      w.pod(s.measured);
      w.pod<uint8_t>(s.detection.has_value());
      if (s.detection) w.pod(*s.detection);
    }
  }
  writeBoxes(w, r.boxes_world);
  writeBoxes(w, r.boxes_lidar);
  w.pod(r.detections);
  w.pod(r.has_scores);
  for (const double t : {r.detect_s, r.track_s, r.smooth_s}) w.pod(t);
  w.commit();
}

std::optional<StageStamp> loadBoxesState(const fs::path& path, uint64_t key, BoxesStageResult& r) {
  return load(path, key, [&](Reader& in) {
    in.pod(r.ran);
    r.tracks.resize(in.pod<uint64_t>());
    for (auto& t : r.tracks) {
      in.pod(t.id);
      in.pod(t.label);
      t.states.resize(in.pod<uint64_t>());
      for (auto& s : t.states) {
        in.pod(s.frame);
        in.pod(s.time_s);
        in.pod(s.box);
        in.pod(s.measured);
        if (in.pod<uint8_t>()) s.detection = in.pod<core::Box3>();
      }
    }
    readBoxes(in, r.boxes_world);
    readBoxes(in, r.boxes_lidar);
    in.pod(r.detections);
    in.pod(r.has_scores);
    for (double* t : {&r.detect_s, &r.track_s, &r.smooth_s}) in.pod(*t);
  });
}

void saveStampOnly(const fs::path& path, const StageStamp& stamp) {
  Writer w(path);
  writeStamp(w, stamp);
  w.commit();
}

std::optional<StageStamp> loadStampOnly(const fs::path& path, uint64_t key) {
  return load(path, key, [](Reader&) {});
}

}  // namespace unilips::pipeline
