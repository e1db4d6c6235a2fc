#pragma once
// Input checks shared by the 3D wall contacts. Internal to shapes/3d/.
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "support/vec3.h"

namespace mushy::dem::internal {

// Unit version of a plane normal; throws when it has no direction.
inline Vec3 unit_plane_normal(Vec3 n, const char* where) {
  const double len = norm(n);
  if (!(len > 0.0) || !std::isfinite(len)) {
    std::ostringstream msg;
    msg << where << ": inward_normal must be a finite non-zero vector (got (" << n.x << ", " << n.y
        << ", " << n.z << "))";
    throw std::invalid_argument(msg.str());
  }
  return n / len;
}

}  // namespace mushy::dem::internal
