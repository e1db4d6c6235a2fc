# Many runs at once: the pool of `mushy run` processes, the speed-against-accuracy study and the
# sweep over working conditions (thesis ch. 3).
# MPI (Open MPI, already deal.II's) spreads the pool over ranks under mpirun or srun; only the
# orchestrator links it, never the services.
find_package(MPI REQUIRED COMPONENTS C)
add_library(mushy_batch STATIC run_pool.cc local_runs.cc mpi_ranks.cc batch_folder.cc study_plan.cc
                               study_analysis.cc study_command.cc sweep_spec.cc sweep_analysis.cc
                               sweep_command.cc response_surface.cc surface_optimiser.cc)
target_link_libraries(mushy_batch PUBLIC mushy_orchestrator PRIVATE PkgConfig::TOMLPP MPI::MPI_C
                                                                    Eigen3::Eigen)
