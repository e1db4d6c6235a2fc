#pragma once
// The 3D math of the engine: support/vec3.h's Vec3 and support/quaternion.h's unit Quaternion
// (body → space), so the engine hands its vectors and orientations to the contact geometry
// (shapes/3d/) without conversion; the free functions come along for unqualified use here.
#include "support/quaternion.h"
#include "support/vec3.h"

namespace mushy::dem3d {

using ::mushy::body_z;
using ::mushy::cross;
using ::mushy::dot;
using ::mushy::hadamard;
using ::mushy::norm;
using ::mushy::norm2;
using ::mushy::normalized;
using ::mushy::Quaternion;
using ::mushy::renormalized;
using ::mushy::rotate;
using ::mushy::rotate_inverse;
using Vec3 = ::mushy::Vec3;

}  // namespace mushy::dem3d
