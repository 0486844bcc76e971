# Benchmarks: programs that measure, never tests.
add_executable(sss-core-bench core_bench.cpp)
target_link_libraries(sss-core-bench PRIVATE sss_core sss_test_support)
set_source_files_properties(core_bench.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
