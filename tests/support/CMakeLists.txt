# The reference-table reader and scorer, shared by the tests and the benchmark's
# accuracy report.
add_library(sss_test_support STATIC reference_table.cpp lit_reference.cpp closed_forms.cpp csv_rows.cpp
                                     halfspace_reference.cpp)
target_include_directories(sss_test_support PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}
                           PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/..)
target_link_libraries(sss_test_support PUBLIC sss_core)
target_compile_definitions(sss_test_support PRIVATE
  SSS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/../data")
