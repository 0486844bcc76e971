# The application, in two parts so that the commands that only compute start fast:
# - sss_cli and the sss-explorer binary: the command line and the commands that do not
#   render (profile, lit, mc, lut, sweep, devices, help); no GL, OSMesa, GLFW or ImGui;
# - sss_viewer and sss_cli_gl: the GL renderers, the window, the headless OSMesa path and
#   the commands that render (render, screenshot, export, figure, bench, the window), which
#   the binary loads on demand as the module lib/sss-explorer-gl.so.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(STB REQUIRED IMPORTED_TARGET stb)
find_package(glfw3 3.3 REQUIRED)
find_package(tinyexr CONFIG REQUIRED)  # Debian libtinyexr-dev: the LUT as OpenEXR
find_package(PNG REQUIRED)             # libpng: the LUT as 16-bit PNG

# Files the non-rendering commands write: PNG (stb), the LUT as EXR and 16-bit PNG.
add_library(sss_files STATIC png_file.cpp lut_file.cpp band_factor_file.cpp text_quoting.cpp
            environment_file.cpp environment_columns.cpp agreement_text.cpp)
target_include_directories(sss_files PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sss_files PUBLIC sss_core PkgConfig::STB tinyexr::tinyexr PNG::PNG)

add_library(sss_viewer STATIC
  sphere_table.cpp
  shape_table.cpp
  gl/gl_api.cpp
  gl/shader.cpp
  gl/sphere_camera.cpp
  gl/sphere_renderer.cpp
  gl/imgui_renderer.cpp
  headless/osmesa_context.cpp
  headless/headless_render.cpp
  headless/plot_figure.cpp
  app/explorer_compute.cpp
  app/session.cpp
  app/view_commands.cpp
  app/user_materials.cpp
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
  app/figures/environment_figure.cpp
  app/figures/beyond_sphere_figure.cpp
  app/figure_launch.cpp
  app/mc_accumulator.cpp
)
target_include_directories(sss_viewer PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sss_viewer PUBLIC sss_core sss_kernels sss_ui sss_files PkgConfig::OSMESA
                                         PkgConfig::IMGUI glfw Threads::Threads
                                         sss_test_support)  # the mpmath table, for the bench

add_library(sss_cli STATIC
  cli/arguments.cpp
  cli/command_support.cpp
  cli/command_tables.cpp
  cli/main_command.cpp
  cli/profile_command.cpp
  cli/sweep_command.cpp
  cli/mc_command.cpp
  cli/lit_command.cpp
  cli/lut_command.cpp
  cli/env_command.cpp
  cli/curvature_table_command.cpp
  cli/environment_options.cpp
  cli/mc_environment.cpp
  cli/mc_ellipsoid.cpp
)
target_include_directories(sss_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sss_cli PUBLIC sss_core sss_kernels sss_files ${CMAKE_DL_LIBS})
target_compile_definitions(sss_cli PRIVATE
  SSS_GL_MODULE_BUILD_PATH="$<TARGET_FILE:sss-explorer-gl>")

add_library(sss_cli_gl STATIC
  cli/rendering_commands.cpp
  cli/render_command.cpp
  cli/bench_command.cpp
  cli/figure_command.cpp
)
target_link_libraries(sss_cli_gl PUBLIC sss_cli sss_viewer)

# The rendering commands as a module the binary loads when one of them runs. Its copies of
# the static libraries stay private (hidden, --exclude-libs), so loading it is cheap and
# binds nothing of the binary's.
add_library(sss-explorer-gl MODULE cli/rendering_module.cpp)
target_link_libraries(sss-explorer-gl PRIVATE sss_cli_gl)
target_link_options(sss-explorer-gl PRIVATE -Wl,--exclude-libs,ALL)
set_target_properties(sss-explorer-gl PROPERTIES PREFIX "" CXX_VISIBILITY_PRESET hidden
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

add_executable(sss-explorer main.cpp)
target_link_libraries(sss-explorer PRIVATE sss_cli)
add_dependencies(sss-explorer sss-explorer-gl)  # `render` and the window need the module
