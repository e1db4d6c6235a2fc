# Liquid cells between spheres (LiquidCells3D): lattices, degenerate tetrahedra, the [6.1] field,
# the exchange rule, the pressure forces, sector volumes and moving versus rebuilding.
if(TARGET mushy_liquid_cells)
  add_executable(mushy_liquid3d_tests cells_3d_test.cc cells_3d_motion_test.cc
                                      cell_liquid_velocity_3d_test.cc)
  target_link_libraries(mushy_liquid3d_tests PRIVATE mushy_liquid_cells GTest::gtest_main)
  gtest_discover_tests(mushy_liquid3d_tests)
endif()
