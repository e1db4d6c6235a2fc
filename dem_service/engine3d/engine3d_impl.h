#pragma once
// The template definitions of Engine3D, by concern. Included by engine3d.cc, which instantiates
// the sphere engine; a new shape kernel instantiates Engine3D<ItsKernel> by including this file.
#include "dem_service/engine3d/engine3d_forces_impl.h"
#include "dem_service/engine3d/engine3d_measure_impl.h"
#include "dem_service/engine3d/engine3d_motion_impl.h"
#include "dem_service/engine3d/engine3d_pack_impl.h"
#include "dem_service/engine3d/engine3d_setup_impl.h"
#include "dem_service/engine3d/engine3d_state_impl.h"
