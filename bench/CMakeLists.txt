# Performance benchmarks (Google Benchmark). They report numbers and ratios measured side by
# side in one run; nothing here is a test. See bench/README.md.
add_executable(contact_bench contact_bench.cc)
target_link_libraries(contact_bench PRIVATE mushy_dem_engine benchmark::benchmark)

add_executable(engine_bench engine_bench.cc)
target_link_libraries(engine_bench PRIVATE mushy_dem_engine benchmark::benchmark)

# Benchmarks of the 3D parts, each in its own file; built when its library is.
if(TARGET mushy_shapes3d AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/contact3d_bench.cc)
  add_executable(contact3d_bench contact3d_bench.cc)
  target_link_libraries(contact3d_bench PRIVATE mushy_shapes3d benchmark::benchmark)
endif()
if(TARGET mushy_dem_engine3d AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/engine3d_bench.cc)
  add_executable(engine3d_bench engine3d_bench.cc)
  target_link_libraries(engine3d_bench PRIVATE mushy_dem_engine3d benchmark::benchmark)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/liquid3d_bench.cc)
  add_executable(liquid3d_bench liquid3d_bench.cc)
  target_link_libraries(liquid3d_bench PRIVATE mushy_liquid_cells benchmark::benchmark)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/liquid2d_bench.cc)
  add_executable(liquid2d_bench liquid2d_bench.cc)
  target_link_libraries(liquid2d_bench PRIVATE mushy_liquid_cells benchmark::benchmark)
endif()
if(TARGET mushy_dem_engine3d AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/billet3d_bench.cc)
  add_executable(billet3d_bench billet3d_bench.cc)
  target_link_libraries(billet3d_bench PRIVATE mushy_dem_scenes)
endif()
# Cost of a coupling exchange through the wire layer against a bare ZeroMQ round trip; runs the
# fem_kinematic service executable as one of its peers (hence the dependency).
if(TARGET fem_kinematic AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/coupling_bench.cc)
  add_executable(coupling_bench coupling_bench.cc coupling_exchanges.cc)
  target_link_libraries(coupling_bench PRIVATE mushy_fem_kinematic mushy_wire benchmark::benchmark)
  add_dependencies(coupling_bench fem_kinematic)
endif()
# The mushy side of bench/peers.py (LAMMPS and LIGGGHTS on the same scene): a plain executable.
if(TARGET mushy_dem_engine3d AND EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/peers_mushy.cc)
  add_executable(peers_mushy peers_mushy.cc)
  target_link_libraries(peers_mushy PRIVATE mushy_dem_engine3d)
endif()
