# The 3D distinct element engine (spheres; spheroids plug in as another shape kernel). It uses
# the 2D engine's scalar normal laws, which are header-only, so it needs no 2D library.
add_library(mushy_dem_engine3d STATIC
  engine3d.cc
  hcp_lattice.cc
  law_registry3d.cc
  metrics3d.cc
  neighbour_list3d.cc
  revolved_profile.cc
  time_step3d.cc)
