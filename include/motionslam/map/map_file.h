// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Map files: a versioned binary snapshot of a Map, to track against later (localisation) or to
/// go on mapping. It holds the camera it was made with, every good keyframe (keypoints,
/// undistorted positions, descriptors, depths, filter verdicts, pyramid scales, image bounds,
/// pose, map point per keypoint, covisibility edges with weights, spanning-tree parent), every
/// good map point (position, normal, distinctive descriptor, observations, reference keyframe,
/// distance range, tracking counts), the id counters, and the loop edges of the pose graph. The
/// keyframe database is derived data: it is rebuilt from the keyframes' descriptors on load.
///
/// Layout (little-endian): "MSMAP\0\0\0", uint32 version (1), uint64 payload size, payload,
/// uint64 FNV-1a hash of the payload. load_map_file() checks the magic, the version, the size
/// (at most 8 GiB), the hash and then every count, index, bound and reference in the payload,
/// so that a truncated, corrupt or foreign file is an Error naming the file and what was wrong,
/// never a crash. The payload streams in 1 MiB blocks (the file is never held whole); each
/// count is checked against the bytes left before anything is allocated for it, and keyframe
/// image bounds must be the camera's (they size the keyframes' search grids).

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "motionslam/core/camera.h"
#include "motionslam/map/map.h"

namespace motionslam {

/// Pairs of keyframe ids joined by a loop edge.
using LoopEdges = std::vector<std::pair<uint64_t, uint64_t>>;

/// Writes `map` (the caller holds its mutex, or nothing else runs) atomically to `path`.
void save_map_file(const std::string& path, const Map& map, const PinholeRgbd& cam,
                   const LoopEdges& loop_edges);

/// Reads `path` into `map`, which must be empty; `cam` must match the file's camera
/// (intrinsics, distortion, size, bf). On any error `map` is left unchanged.
void load_map_file(const std::string& path, Map& map, const PinholeRgbd& cam,
                   LoopEdges& loop_edges);

}  // namespace motionslam
