#include "mawpf/model/step_footprint.hpp"

namespace mawpf {

std::string to_string(FollowerMode mode) { return mode == FollowerMode::kForbid ? "forbid" : "allow"; }

bool steps_collide(const StepFootprint& a, const StepFootprint& b, FollowerMode mode) {
  bool hit = false;
  if (mode == FollowerMode::kForbid) {
    a.for_each_swept([&](int c) { hit = hit || b.sweeps(c); });
    return hit;
  }
  a.for_each_entered([&](int c) { hit = hit || b.enters(c); });
  return hit || (a.enters(b.start) && b.enters(a.start));  // swap
}

}  // namespace mawpf
