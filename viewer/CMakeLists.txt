# The application: command line, GL renderers, the headless OSMesa path.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(glfw3 3.3 REQUIRED)
find_package(tinyexr CONFIG REQUIRED)  # Debian libtinyexr-dev: the LUT as OpenEXR
find_package(PNG REQUIRED)             # libpng: the LUT as 16-bit PNG

add_library(sss_viewer STATIC
  sphere_table.cpp
  png_file.cpp
  lut_file.cpp
  gl/gl_api.cpp
  gl/shader.cpp
  gl/sphere_camera.cpp
  gl/sphere_renderer.cpp
  gl/imgui_renderer.cpp
  headless/osmesa_context.cpp
  headless/headless_render.cpp
  headless/plot_figure.cpp
  app/explorer_compute.cpp
  app/renderer_overlays.cpp
  app/explorer_app.cpp
  app/figure_export.cpp
  app/headless_screenshot.cpp
  app/window_main.cpp
  app/speed_accuracy.cpp
  app/speed_probe.cpp
  app/figures.cpp
  app/figure_support.cpp
  app/figures/terminator_figure.cpp
  app/figures/lit_spheres_figure.cpp
  app/figures/preintegrated_lut_figure.cpp
  app/figures/model_scoreboard_figure.cpp
  app/figure_launch.cpp
  app/mc_accumulator.cpp
)
target_include_directories(sss_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sss_viewer PUBLIC sss_core sss_kernels sss_ui PkgConfig::OSMESA PkgConfig::STB
                                         PkgConfig::IMGUI glfw Threads::Threads
                                         sss_test_support)  # the mpmath table, for the bench
target_link_libraries(sss_viewer PUBLIC tinyexr::tinyexr PNG::PNG)  # lut_file.cpp

add_library(sss_cli STATIC
  cli/arguments.cpp
  cli/command_support.cpp
  cli/command_tables.cpp
  cli/main_command.cpp
  cli/profile_command.cpp
  cli/render_command.cpp
  cli/sweep_command.cpp
  cli/bench_command.cpp
  cli/figure_command.cpp
  cli/mc_command.cpp
  cli/lit_command.cpp
  cli/lut_command.cpp
)
target_include_directories(sss_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sss_cli PUBLIC sss_core sss_kernels sss_viewer)

add_executable(sss-explorer main.cpp)
target_link_libraries(sss-explorer PRIVATE sss_cli)
