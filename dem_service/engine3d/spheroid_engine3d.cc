// The spheroid engine: Engine3D over the spheroid kernel (its own translation unit, so the two
// instantiations compile in parallel).
#include "dem_service/engine3d/engine3d_impl.h"

namespace mushy::dem3d {

template class Engine3D<SpheroidKernel>;

}  // namespace mushy::dem3d
