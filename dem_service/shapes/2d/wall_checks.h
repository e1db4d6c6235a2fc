#pragma once
// Input checks shared by the 2D wall contacts (ellipse and disc); unit_wall_normal() is the
// one of unit_normal.h, shared with 3D. Internal to shapes/.
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "dem_service/shapes/unit_normal.h"
#include "support/vec2.h"

namespace mushy::dem::internal {

// Parameter t of x projected on p0 + t (p1 − p0); checks that n is perpendicular to the segment.
inline double segment_parameter(Vec2 p0, Vec2 p1, Vec2 unit_n, Vec2 x, const char* where) {
  const Vec2 t = p1 - p0;
  const double len2 = norm2(t);
  if (!(len2 > 0.0) || std::abs(dot(t, unit_n)) > 1e-6 * std::sqrt(len2)) {
    std::ostringstream msg;
    msg << where << ": the segment must have distinct end points and inward_normal must be "
        << "perpendicular to p1 - p0 (got p0 = (" << p0.x << ", " << p0.y << "), p1 = (" << p1.x
        << ", " << p1.y << "), normal = (" << unit_n.x << ", " << unit_n.y << "))";
    throw std::invalid_argument(msg.str());
  }
  return dot(x - p0, t) / len2;
}

}  // namespace mushy::dem::internal
