#pragma once
// The liquid cells' 3D vector is the shared one (support/vec3.h): one type for the cells, the
// 3D engine and the geometry, so grain positions pass without conversion.
#include "support/vec3.h"

namespace mushy::dem::liquid {

using Vec3 = mushy::Vec3;

}  // namespace mushy::dem::liquid
