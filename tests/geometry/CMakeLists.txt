# 2D contact geometry: analytic cases, brute-force references and a randomised sweep.
add_executable(mushy_geometry_tests
  support_test.cc
  pair_contact_test.cc
  wall_contact_test.cc
  disc_contact_test.cc
  pw_newton_test.cc
  sweep_test.cc
)
target_link_libraries(mushy_geometry_tests PRIVATE mushy_shapes GTest::gtest_main)
gtest_discover_tests(mushy_geometry_tests)
