# Many runs at once: the pool of `mushy run` processes, the speed-against-accuracy study and the
# sweep over working conditions (thesis ch. 3).
add_library(mushy_batch STATIC run_pool.cc batch_folder.cc study_plan.cc study_analysis.cc
                               study_command.cc sweep_spec.cc sweep_analysis.cc sweep_command.cc
                               response_surface.cc surface_optimiser.cc)
target_link_libraries(mushy_batch PUBLIC mushy_orchestrator PRIVATE PkgConfig::TOMLPP Eigen3::Eigen)
