#include "dem_service/service3d/scene3d.h"

#include <stdexcept>

#include "dem_service/service3d/billet_scene3d.h"
#include "dem_service/service3d/capsule_scene3d.h"

namespace mushy::dem {

std::unique_ptr<Scene3D> make_scene_3d(const v1::DemSetup& setup) {
  if (setup.scene() == v1::SCENE_BILLET) return std::make_unique<BilletScene3D>(setup);
  if (setup.grains().shape() == v1::GRAIN_SHAPE_SPHERE)
    return std::make_unique<CapsuleScene3D<dem3d::SphereKernel>>(setup);
  return std::make_unique<CapsuleScene3D<dem3d::SpheroidKernel>>(setup);
}

}  // namespace mushy::dem
