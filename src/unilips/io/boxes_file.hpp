#pragma once
// Files of oriented 3D boxes (core::Box3): per-frame text files and nuScenes-style results JSON.
//
// Per-frame text ("KITTI-tracking-style": one object per line, track id, type, 3D box, score).
// Lines starting with '#' and blank lines are skipped; every other line holds 14 or 15
// whitespace-separated columns:
//   track_id class moving x y z length width height yaw vx vy vz num_points [score]
//   track_id    integer, -1 = not tracked
//   class       SemanticKITTI class name ("car", "person", ...; a moving-* name sets moving and
//               is stored as its static class) or decimal id
//   moving      0 or 1
//   x y z       m, box centre (LiDAR frame at the frame time for per-frame files)
//   length width height   m, length along yaw; none negative
//   yaw         rad about +z
//   vx vy vz    m/s; vz is read and dropped (Box3 has no vertical velocity), written as 0
//   num_points  integer >= 0, LiDAR points inside the box
//   score       confidence; absent in the simulator's ground truth (gt/boxes/<frame>.txt, 14
//               columns), where it reads as 1
// writeFrameBoxes writes the 15-column form with a '#' header line; numbers are written in
// their shortest round-trip form, so a read gives back exactly the written values.
//
// nuScenes results JSON (one file per log, the devkit's detection / tracking submission format):
//   {"meta": {"use_lidar": true, "use_camera": false, "use_radar": false, "use_map": false,
//             "use_external": false, "description": "..."},
//    "results": {"<frame>": [{"sample_token": "<frame>", "translation": [x, y, z],
//                             "size": [width, length, height], "rotation": [w, x, y, z],
//                             "velocity": [vx, vy], "detection_name": "car",
//                             "detection_score": s, "attribute_name": "vehicle.moving",
//                             "tracking_id": "7", "tracking_name": "car",
//                             "tracking_score": s}, ...], ...}}
// size is nuScenes' w, l, h order (Box3 is l, w, h); rotation is the unit quaternion of the yaw
// about +z (w = cos(yaw/2), z = sin(yaw/2)); tracking_id is the track id as text.
// Class mapping SemanticKITTI -> nuScenes (moving-* ids first through core::toStatic):
//   car -> car, truck -> truck, bus -> bus, other-vehicle -> trailer, person -> pedestrian,
//   bicyclist and bicycle -> bicycle, motorcyclist and motorcycle -> motorcycle.
// Attribute from the moving flag: vehicles vehicle.moving / vehicle.parked, pedestrians
// pedestrian.moving / pedestrian.standing, two-wheelers cycle.with_rider (moving) /
// cycle.without_rider (not moving).
// Reading maps back: trailer -> other-vehicle; bicycle / motorcycle with cycle.with_rider ->
// bicyclist / motorcyclist, otherwise bicycle / motorcycle; moving = the attribute is
// vehicle.moving, pedestrian.moving or cycle.with_rider. So a standing bicyclist reads back as
// a (parked) bicycle. The JSON holds no point counts: num_points reads as 0; a missing or
// non-integer tracking_id reads as -1; the score is detection_score.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "unilips/core/box.hpp"

namespace unilips::io {

// Throws InputError naming the file and line on a missing file, a line without 14 or 15
// columns, an unknown class, a moving flag other than 0 / 1, a non-finite or non-numeric value,
// a negative size or a non-integer / negative num_points.
std::vector<core::Box3> readFrameBoxes(const std::filesystem::path& path);

// 15-column form with a header line; atomic.
void writeFrameBoxes(const std::filesystem::path& path, const std::vector<core::Box3>& boxes);

// nuScenes name of a SemanticKITTI class ("car", "pedestrian", ...); "" when it has none.
std::string nuscenesName(uint16_t label);

// boxes_world[i] are the boxes of frame_names[i] (any common frame, usually the world frame).
// Throws std::invalid_argument when the sizes differ, a frame name repeats or a box has a
// class without a nuScenes name; atomic.
void writeNuscenesJson(const std::filesystem::path& path,
                       const std::vector<std::string>& frame_names,
                       const std::vector<std::vector<core::Box3>>& boxes_world,
                       const std::string& description);

// Frame name -> boxes. Throws InputError naming the file (and, for a bad box, the frame and
// index) on a missing file, malformed JSON, a missing "results" object, a box without the
// fields above, wrongly sized arrays, non-finite numbers or an unknown detection_name.
std::map<std::string, std::vector<core::Box3>> readNuscenesJson(const std::filesystem::path& path);

}  // namespace unilips::io
