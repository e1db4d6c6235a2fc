#pragma once
// The 3D grains (and their liquid tetrahedra) as a contract Frame with dimension 3.
#include "dem_service/engine/liquid/cells/liquid_cells_3d.h"
#include "dem_service/engine3d/particles3d.h"
#include "mushy/v1/mushy.pb.h"

namespace mushy::dem {

v1::Frame frame_of_3d(const dem3d::Particles3D& p, const liquid::LiquidCells3D* cells = nullptr);

}  // namespace mushy::dem
