#pragma once
// DemSetup → the 3D engine's parameters (axisymmetric runs: spheroids or spheres).
#include "dem_service/engine3d/engine3d_params.h"
#include "mushy/v1/mushy.pb.h"

namespace mushy::dem {

// Throws std::invalid_argument naming the setup field, its value and what 3D allows.
dem3d::Engine3DParams engine3d_params_from(const v1::DemSetup& s);
// time.time_scaling of the 3D scenes, checked >= 1 as the 2D engine does.
double time_scaling_from(const v1::TimeParams& t);

}  // namespace mushy::dem
