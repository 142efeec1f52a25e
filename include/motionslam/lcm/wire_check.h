// Copyright (c) 2026, the motionslam developers. BSD-3-Clause.
#pragma once
/// \file
/// Size checks on the encoded bytes of messages with variable-length arrays, done before the
/// generated decoder runs: lcm-gen's decoders resize their vectors from the length fields before
/// they look at the buffer, so a corrupt length (e.g. map_points_t::n = 2e9) would allocate
/// gigabytes. Each check walks the length fields (big endian, as LCM encodes) and accepts only a
/// buffer whose size is exactly what they declare. Node::subscribe() runs them for every message.

namespace motionslam_lcm {
class rgbd_frame_t;
class map_points_t;
class planes_t;
class plane_t;
class mobile_objects_t;
}  // namespace motionslam_lcm

namespace motionslam::lcmio {

/// Messages without variable-length arrays: the decoder's own bounds checks suffice. (Message
/// bytes here include LCM's 8-byte type fingerprint, as handlers receive them.)
template <class Msg>
bool wire_plausible(const Msg*, const void*, int) {
  return true;
}
/// color_size and depth_size are >= 0 and the buffer holds exactly both arrays.
bool wire_plausible(const motionslam_lcm::rgbd_frame_t*, const void* data, int size);
/// n >= 0 and the buffer holds exactly n points.
bool wire_plausible(const motionslam_lcm::map_points_t*, const void* data, int size);
/// n_inliers >= 0 and the buffer holds exactly the plane (a nested type: decoded alone only by
/// tests and the fuzzer, but never unchecked).
bool wire_plausible(const motionslam_lcm::plane_t*, const void* data, int size);
/// n_planes >= 0, every plane's n_inliers >= 0, and the buffer holds exactly all of them.
bool wire_plausible(const motionslam_lcm::planes_t*, const void* data, int size);
/// n >= 0 and the buffer holds exactly n objects.
bool wire_plausible(const motionslam_lcm::mobile_objects_t*, const void* data, int size);

/// What Node::subscribe() does with a received message: the size checks above, then the
/// generated decoder, which must consume exactly `size` bytes. False: malformed.
template <class Msg>
bool decode_checked(const void* data, int size, Msg& m) {
  if (!wire_plausible(static_cast<const Msg*>(nullptr), data, size)) return false;
  return m.decode(data, 0, size) == size;
}

}  // namespace motionslam::lcmio
