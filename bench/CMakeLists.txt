# Performance benchmarks (Google Benchmark). They report numbers and ratios measured side by
# side in one run; nothing here is a test. See bench/README.md.
add_executable(contact_bench contact_bench.cc)
target_link_libraries(contact_bench PRIVATE mushy_dem_engine benchmark::benchmark)

add_executable(engine_bench engine_bench.cc)
target_link_libraries(engine_bench PRIVATE mushy_dem_engine benchmark::benchmark)
