add_executable(dem3d_engine_test
  collision3d_test.cc
  drag3d_test.cc
  neighbour3d_test.cc
  packing3d_test.cc
  rigid_body_test.cc
  sphere_integrator_test.cc
  spheroid3d_test.cc
  walls3d_test.cc)
target_link_libraries(dem3d_engine_test PRIVATE mushy_dem_scenes GTest::gtest_main)
gtest_discover_tests(dem3d_engine_test DISCOVERY_TIMEOUT 60)

# The mushy billet of thesis chapter 6 (liquid cells through the engine's external-load hook).
add_executable(dem3d_billet_test billet3d_test.cc)
target_link_libraries(dem3d_billet_test PRIVATE mushy_dem_scenes GTest::gtest_main)
gtest_discover_tests(dem3d_billet_test DISCOVERY_TIMEOUT 60)

# The 3D engine's checkpoint file (write_state / read_state) and per-segment profile forces.
add_executable(dem3d_state_test segment_force3d_test.cc state_file3d_test.cc)
target_link_libraries(dem3d_state_test PRIVATE mushy_dem_scenes GTest::gtest_main)
gtest_discover_tests(dem3d_state_test DISCOVERY_TIMEOUT 60)

# The contact law a shipped case gets: case file → DemSetup → engine parameters → registry.
add_executable(dem3d_case_law_test case_contact_law_test.cc)
target_link_libraries(dem3d_case_law_test PRIVATE mushy_dem_scenes mushy_setup GTest::gtest_main)
target_compile_definitions(dem3d_case_law_test PRIVATE MUSHY_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
gtest_discover_tests(dem3d_case_law_test DISCOVERY_TIMEOUT 60)
