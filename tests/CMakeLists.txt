# Catch2 v2 tests through CTest; folders mirror the code they test.
include(Catch)

add_executable(sss-tests
  main.cpp
  core/test_medium.cpp
  core/test_dipole.cpp
  core/test_bessel_blocks.cpp
  core/test_legendre_sum.cpp
  core/test_sphere_checks.cpp
  core/test_series_bound.cpp
  core/test_sphere_reference.cpp
  core/sphere/test_model_reference.cpp
  core/sphere/test_sphere_models.cpp
  core/sphere/test_single_scattering.cpp
  core/sphere/test_curvature_correction.cpp
  core/test_kelvin_closed_form.cpp
  core/test_domain_grid.cpp
  core/test_extended_reference.cpp
  core/test_curvature_study.cpp
  core/test_monte_carlo.cpp
  core/test_monte_carlo_environment.cpp
  core/test_monte_carlo_ellipsoid.cpp
  core/numerics/test_quadrature.cpp
  core/lighting/test_distant_light.cpp
  core/lighting/test_lit_pipeline.cpp
  core/lighting/test_penner_lut.cpp
  core/lighting/test_environment.cpp
  core/lighting/test_band_factors.cpp
  core/renderer/test_photon_beam_diffusion.cpp
  core/renderer/test_normalized_diffusion.cpp
  core/renderer/test_directional_dipole.cpp
  core/renderer/test_renderer_models.cpp
  viewer/test_profile_command.cpp
  viewer/test_csv_number.cpp
  viewer/test_renderer_columns.cpp
  viewer/test_lut_command.cpp
  viewer/test_env_command.cpp
  viewer/test_render.cpp
  viewer/test_explorer_ui.cpp
  viewer/test_bench_command.cpp
  ui/test_heatmap.cpp
  viewer/test_figure_command.cpp
  kernels/test_opencl_probe.cpp
)
target_include_directories(sss-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
file(MAKE_DIRECTORY ${CMAKE_BINARY_DIR}/test-output)
target_compile_definitions(sss-tests PRIVATE
  SSS_TEST_DATA_DIR="${CMAKE_CURRENT_SOURCE_DIR}/data"
  SSS_TEST_OUTPUT_DIR="${CMAKE_BINARY_DIR}/test-output"
  SSS_EXPLORER_BINARY="$<TARGET_FILE:sss-explorer>")
target_link_libraries(sss-tests PRIVATE sss_core sss_cli_gl sss_viewer sss_test_support Catch2::Catch2 Boost::boost)
add_dependencies(sss-tests sss-explorer)  # the export menu test runs the real binary
catch_discover_tests(sss-tests)

# The real binary, end to end: exit codes, stderr, nothing on stdout for bad input.
add_test(NAME cli.profile_binary
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/profile_binary_test.sh $<TARGET_FILE:sss-explorer>)

# OpenCL: its own executable, so that a machine without a device reports it skipped.
add_executable(sss-opencl-tests kernels/opencl_main.cpp kernels/test_opencl_series.cpp
                                kernels/test_opencl_mc.cpp)
target_include_directories(sss-opencl-tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sss-opencl-tests PRIVATE sss_kernels sss_cli sss_test_support Catch2::Catch2)
add_test(NAME opencl COMMAND sss-opencl-tests)
set_tests_properties(opencl PROPERTIES SKIP_RETURN_CODE 77)

# A broken OpenCL driver (a fake ICD that aborts or hangs) must not take any command down.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/kernels/broken_driver.cmake)
  include(${CMAKE_CURRENT_SOURCE_DIR}/kernels/broken_driver.cmake)
endif()
# A driver that crashes or hangs after enumeration (in the OpenCL worker): the same.
include(${CMAKE_CURRENT_SOURCE_DIR}/kernels/worker_fault.cmake)

# The binary's start: no GL for the commands that only compute; the GL module on demand.
add_test(NAME cli.fast_start
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/viewer/fast_start_test.sh $<TARGET_FILE:sss-explorer>)
