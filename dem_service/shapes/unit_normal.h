#pragma once
// The wall-normal input check of the 2D and 3D wall contacts (lines, segments, planes), written
// once for Vec2 and Vec3. Internal to shapes/.
#include <cmath>
#include <sstream>
#include <stdexcept>

namespace mushy::dem::internal {

// Unit version of a wall normal; throws when it has no direction.
template <class Vec>
Vec unit_wall_normal(Vec n, const char* where) {
  const double len = norm(n);
  if (!(len > 0.0) || !std::isfinite(len)) {
    std::ostringstream msg;
    msg << where << ": inward_normal must be a finite non-zero vector (got (" << n.x << ", " << n.y;
    if constexpr (requires { n.z; }) msg << ", " << n.z;
    msg << "))";
    throw std::invalid_argument(msg.str());
  }
  return n / len;
}

}  // namespace mushy::dem::internal
