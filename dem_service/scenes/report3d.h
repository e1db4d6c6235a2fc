#pragma once
// The 3D grains in the contract: a Frame with dimension 3 (and the liquid tetrahedra), and the
// part of a DemReport that every 3D scene fills the same way (the grains' state, A and its
// (r, z) distribution, contacts, failures, timings); the scenes add their walls' pressures.
#include "dem_service/engine3d/engine3d.h"
#include "dem_service/liquid/cells/liquid_cells_3d.h"
#include "dem_service/metrics/metrics3d.h"
#include "dem_service/particles/particles3d.h"
#include "mushy/v1/mushy.pb.h"

namespace mushy::dem {

v1::Frame frame_of_3d(const dem3d::Particles3D& p, const liquid::LiquidCells3D* cells = nullptr);

// `at` is the interface the increment ended on, `time` the DEM's clock; crop loss and the
// cropped A are NaN (plane-strain measures).
v1::DemReport grains_report_3d(const dem3d::IncrementStats3D& s, const dem3d::Measures3D& m,
                               const dem3d::GridRZ& grid, const v1::InterfaceState& at,
                               double time);

}  // namespace mushy::dem
