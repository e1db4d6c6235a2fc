# Units, case schema and validation, and the case -> setup translation.
set(MUSHY_BAD_CASES ${CMAKE_CURRENT_SOURCE_DIR}/../../cases/bad)

add_executable(units_test units_test.cc)
target_link_libraries(units_test PRIVATE mushy_support GTest::gtest_main)
gtest_discover_tests(units_test)

add_executable(case_test case_test.cc)
target_link_libraries(case_test PRIVATE mushy_support GTest::gtest_main)
target_compile_definitions(case_test PRIVATE MUSHY_BAD_CASES="${MUSHY_BAD_CASES}")
gtest_discover_tests(case_test)

add_executable(case_setup_test case_setup_test.cc)
target_link_libraries(case_setup_test PRIVATE mushy_setup GTest::gtest_main)
target_compile_definitions(case_setup_test
                           PRIVATE MUSHY_CASES="${CMAKE_CURRENT_SOURCE_DIR}/../../cases")
gtest_discover_tests(case_setup_test)

add_executable(keys_reach_wire_test keys_reach_wire_test.cc)
target_link_libraries(keys_reach_wire_test PRIVATE mushy_setup GTest::gtest_main)
gtest_discover_tests(keys_reach_wire_test)
