# The DEM service. Building blocks by concern, each a folder: shapes/ (2D and 3D contact
# geometry), contact/ (laws and their registries), neighbours/ (the Verlet lists of both
# dimensions), walls/, liquid/ (drag laws, liquid cells), metrics/, particles/, state/
# (checkpoint files), common/; the two integrating engines side by side (engine2d/, engine3d/);
# the scenes a run is made of (scenes/); the service itself.
add_subdirectory(shapes/2d)
add_subdirectory(shapes/3d)
add_subdirectory(liquid/cells)

# The liquid's velocity in a sealed cavity (mean-value interpolation of the wall's motion), for
# drag relative to the liquid.
add_library(mushy_liquid_flow STATIC liquid/cavity_flow.cc)

# The checkpoint file format (binary sections, checksummed, atomic rename): every scene's state.
add_library(mushy_dem_state_file STATIC state/state_file.cc)

# The engines' worker threads (common/thread_pool.h): chunked loops whose results do not depend
# on the thread count.
add_library(mushy_dem_threads STATIC common/thread_pool.cc)
target_link_libraries(mushy_dem_threads PUBLIC Threads::Threads)

# The contact laws of both dimensions, registered by name (contact/law_registry.h).
add_library(mushy_dem_contact STATIC contact/law_registry.cc)

# The plane-strain engine [2.1] and the building blocks only it uses.
add_library(mushy_dem_engine STATIC
  engine2d/engine.cc
  engine2d/engine_measure.cc
  engine2d/engine_params.cc
  engine2d/engine_state.cc
  engine2d/time_step.cc
  metrics/alignment.cc
  metrics/crop.cc
  neighbours/neighbour_list2d.cc
  walls/wall_polygon.cc)
target_link_libraries(mushy_dem_engine PUBLIC mushy_dem_contact mushy_shapes mushy_liquid_cells
                                              mushy_liquid_flow mushy_dem_state_file
                                              mushy_dem_threads)

# The 3D engine (spheres and prolate spheroids, each a shape kernel) [4.1–4.25]; the spheroid
# kernel calls the 3D contact geometry (mushy_shapes3d).
add_library(mushy_dem_engine3d STATIC
  engine3d/engine3d.cc
  engine3d/hcp_lattice.cc
  engine3d/spheroid_engine3d.cc
  engine3d/time_step3d.cc
  metrics/metrics3d.cc
  neighbours/neighbour_list3d.cc
  walls/revolved_profile.cc)
target_link_libraries(mushy_dem_engine3d PUBLIC mushy_dem_contact mushy_shapes3d mushy_liquid_flow
                                                mushy_dem_state_file mushy_dem_threads)

# The scenes behind the service (scenes/scene.h): the plane-strain capsule or billet, the
# axisymmetric capsule of spheroids or spheres, the billet of spheres with liquid tetrahedra.
add_library(mushy_dem_scenes STATIC
  scenes/billet3d.cc
  scenes/billet_scene3d.cc
  scenes/capsule_scene3d.cc
  scenes/cavity_liquid.cc
  scenes/make_scene.cc
  scenes/params3d.cc
  scenes/plane_scene.cc
  scenes/report3d.cc
  scenes/scene_parameters.cc)
target_link_libraries(mushy_dem_scenes PUBLIC mushy_dem_engine mushy_dem_engine3d
                                              mushy_liquid_cells mushy_wire mushy_proto
                                              mushy_enum_names)

add_library(mushy_dem_service STATIC dem_service.cc)
target_link_libraries(mushy_dem_service PUBLIC mushy_dem_scenes mushy_wire mushy_proto)

add_executable(dem_service main.cc)
target_link_libraries(dem_service PRIVATE mushy_dem_service)
