# The application: command line now; window, GL and headless rendering join it later.
add_library(sss_cli STATIC
  cli/arguments.cpp
  cli/main_command.cpp
  cli/profile_command.cpp
)
target_include_directories(sss_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(sss_cli PUBLIC sss_core sss_kernels)

add_executable(sss-explorer main.cpp)
target_link_libraries(sss-explorer PRIVATE sss_cli)
