add_executable(dem_engine_test collision_test.cc drag_test.cc law_registry_test.cc metrics_test.cc threads_test.cc
                               neighbour_test.cc thickness_test.cc
                               packing_test.cc segment_pressure_test.cc
                               state_file_test.cc wall_test.cc)
target_link_libraries(dem_engine_test PRIVATE mushy_dem_engine mushy_enum_names GTest::gtest_main)
gtest_discover_tests(dem_engine_test DISCOVERY_TIMEOUT 60)
