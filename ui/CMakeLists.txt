# ImGui panels: edit ExplorerParams, show results; no physics, no GL.
add_library(sss_ui STATIC explorer_params.cpp controls_panel.cpp plot.cpp speed_panel.cpp)
target_sources(sss_ui PRIVATE heatmap.cpp sphere_toolbar.cpp)
target_include_directories(sss_ui PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sss_ui PUBLIC sss_core PkgConfig::IMGUI)
