# Many runs at once: the pool of `mushy run` processes and the speed-against-accuracy study.
add_library(mushy_batch STATIC run_pool.cc study_plan.cc study_analysis.cc study_command.cc)
target_link_libraries(mushy_batch PUBLIC mushy_orchestrator)
