# A minimal service executable for the child-process tests (speaks the FEM side, backend "echo").
add_executable(wire_echo_service echo_service.cc)
target_link_libraries(wire_echo_service PRIVATE mushy_wire)

add_executable(wire_test
  protocol_test.cc
  interface_kind_test.cc
  server_client_test.cc
  child_process_test.cc
  service_args_test.cc
  run_keys_test.cc)
target_link_libraries(wire_test PRIVATE mushy_wire GTest::gtest_main)
target_compile_definitions(wire_test PRIVATE WIRE_ECHO_SERVICE="$<TARGET_FILE:wire_echo_service>")
add_dependencies(wire_test wire_echo_service)
gtest_discover_tests(wire_test)
