add_executable(dem3d_engine_test
  collision3d_test.cc
  drag3d_test.cc
  neighbour3d_test.cc
  packing3d_test.cc
  rigid_body_test.cc
  walls3d_test.cc)
target_link_libraries(dem3d_engine_test PRIVATE mushy_dem_engine3d GTest::gtest_main)
gtest_discover_tests(dem3d_engine_test DISCOVERY_TIMEOUT 60)
