cmake_minimum_required(VERSION 3.18)
project(sss_sphere_explorer VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)

option(SSS_SANITIZE "Build with address and undefined-behaviour sanitizers" OFF)
option(SSS_BUILD_TESTS "Build the Catch2 tests" ON)

add_compile_options(-Wall -Wextra -Wpedantic -Wshadow)
# Position-independent throughout: the static libraries go into the rendering module and
# the Python module too. No semantic interposition, so that calls within a library stay
# direct and inlinable, as in an executable.
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
add_compile_options(-fno-semantic-interposition)
if(SSS_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Threads REQUIRED)
find_package(Boost 1.74 REQUIRED)  # Boost.Math is header-only: used by tests and the naive baseline

add_subdirectory(core)
add_subdirectory(kernels)
find_package(PkgConfig REQUIRED)
pkg_check_modules(IMGUI REQUIRED IMPORTED_TARGET GLOBAL imgui)
add_subdirectory(ui)
add_subdirectory(viewer)
add_subdirectory(tests/support)
add_subdirectory(bench)

if(SSS_BUILD_TESTS)
  enable_testing()
  find_package(Catch2 2 REQUIRED)
  add_subdirectory(tests)
endif()

# The Python module sss_sphere (pybind11), built into build/python.
if(EXISTS ${PROJECT_SOURCE_DIR}/python/CMakeLists.txt)
  add_subdirectory(python)
endif()
