add_subdirectory(setup)
add_subdirectory(results)
add_subdirectory(coupling)

add_library(mushy_orchestrator STATIC stroke_run.cc progress_line.cc service_handle.cc
                                      checkpoint_log.cc quasi_static_watch.cc)
target_link_libraries(mushy_orchestrator PUBLIC mushy_setup mushy_results mushy_coupling mushy_wire)
target_compile_definitions(mushy_orchestrator PRIVATE MUSHY_SOFTWARE_VERSION="${PROJECT_VERSION}")
add_subdirectory(scheme)
add_subdirectory(batch)

# lsan_suppressions.cc: linked into every executable that draws text with cairo.
add_executable(mushy main.cc results/lsan_suppressions.cc)
target_link_libraries(mushy PRIVATE mushy_orchestrator mushy_batch CLI11::CLI11)
target_compile_definitions(mushy PRIVATE MUSHY_SOFTWARE_VERSION="${PROJECT_VERSION}")
