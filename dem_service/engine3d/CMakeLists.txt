# The 3D distinct element engine (spheres and prolate spheroids, each a shape kernel). It uses
# the 2D engine's scalar normal laws (header-only) and state-file classes (below); the
# spheroid kernel calls the 3D contact geometry (mushy_shapes3d).
add_library(mushy_dem_engine3d STATIC
  billet3d.cc
  engine3d.cc
  hcp_lattice.cc
  law_registry3d.cc
  metrics3d.cc
  neighbour_list3d.cc
  revolved_profile.cc
  spheroid_engine3d.cc
  time_step3d.cc)
target_link_libraries(mushy_dem_engine3d PUBLIC mushy_shapes3d)
# The checkpoint file (write_state / read_state): the state-file classes both engines use.
target_link_libraries(mushy_dem_engine3d PUBLIC mushy_dem_state_file)
# The mushy billet of thesis chapter 6 couples the liquid cells through the external-load hook.
target_link_libraries(mushy_dem_engine3d PUBLIC mushy_liquid_cells)
