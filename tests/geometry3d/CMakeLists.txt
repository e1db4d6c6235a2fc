# 3D contact geometry: quaternions, closed forms, brute-force references, random sweeps.
add_executable(mushy_geometry3d_tests
  quaternion_test.cc
  spheroid_test.cc
  plane_contact_test.cc
  pair_contact_test.cc
  frustum_contact_test.cc
  capsule_bound_test.cc
)
target_link_libraries(mushy_geometry3d_tests PRIVATE mushy_shapes3d GTest::gtest_main)
gtest_discover_tests(mushy_geometry3d_tests)
