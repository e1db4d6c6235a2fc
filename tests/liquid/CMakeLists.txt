# Liquid-pressure cells: lattices, degenerate cells, the flow field, the exchange rule, the
# pressure forces, volume constancy and moving versus rebuilding; the liquid's velocity in a
# sealed cavity.
if(TARGET mushy_liquid_cells)
  add_executable(mushy_liquid_tests
    cavity_flow_test.cc
    cell_liquid_velocity_test.cc
    cells_2d_test.cc
    laws_test.cc
  )
  target_link_libraries(mushy_liquid_tests PRIVATE mushy_liquid_cells mushy_liquid_flow
                                                   GTest::gtest_main)
  gtest_discover_tests(mushy_liquid_tests)
endif()
