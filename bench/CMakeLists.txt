# Benchmarks: programs that measure and write their tables into the README, never tests.
find_package(Python3 COMPONENTS Interpreter REQUIRED)  # the scipy peer of the process bench
add_executable(sss-process-bench process_bench.cpp)
target_compile_definitions(sss-process-bench PRIVATE
  SSS_EXPLORER_BINARY="$<TARGET_FILE:sss-explorer>"
  SSS_PYTHON="${Python3_EXECUTABLE}"
  SSS_SCIPY_PEER="${CMAKE_CURRENT_SOURCE_DIR}/scipy_peer.py")
add_dependencies(sss-process-bench sss-explorer)

add_executable(sss-bench bench.cpp)
target_compile_definitions(sss-bench PRIVATE
  SSS_PROCESS_BENCH_BINARY="$<TARGET_FILE:sss-process-bench>")
add_dependencies(sss-bench sss-process-bench)
target_link_libraries(sss-bench PRIVATE sss_core sss_kernels sss_viewer sss_test_support
                                        Boost::boost)
set_source_files_properties(bench.cpp PROPERTIES COMPILE_OPTIONS "-ffp-contract=fast")
