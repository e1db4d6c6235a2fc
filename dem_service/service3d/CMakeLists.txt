# The DEM service's 3D scenes (axisymmetric runs): the capsule of spheroids or spheres and the
# billet of spheres with liquid tetrahedra, on the 3D engine.
add_library(mushy_dem_service3d STATIC
  billet_scene3d.cc
  capsule_scene3d.cc
  meridian_profile.cc
  params3d.cc
  report3d.cc
  scene3d.cc)
target_link_libraries(mushy_dem_service3d PUBLIC mushy_dem_engine3d mushy_wire mushy_proto)
