#include <stdexcept>

#include "dem_service/scenes/billet_scene3d.h"
#include "dem_service/scenes/capsule_scene3d.h"
#include "dem_service/scenes/plane_scene.h"
#include "dem_service/scenes/scene.h"

namespace mushy::dem {

std::unique_ptr<Scene> make_scene(const v1::DemSetup& setup) {
  if (setup.dimension() != v1::DIMENSION_AXISYMMETRIC) return std::make_unique<PlaneScene>(setup);
  if (setup.scene() == v1::SCENE_BILLET) return std::make_unique<BilletScene3D>(setup);
  if (setup.grains().shape() == v1::GRAIN_SHAPE_SPHERE)
    return std::make_unique<CapsuleScene3D<dem3d::SphereKernel>>(setup);
  return std::make_unique<CapsuleScene3D<dem3d::SpheroidKernel>>(setup);
}

}  // namespace mushy::dem
