# The Python module sss_sphere (pybind11): profile, lit and mc as numpy arrays, computed by
# the command line's own table functions (viewer/cli/command_tables.h). Built into
# ${CMAKE_BINARY_DIR}/python: PYTHONPATH=build/python python3 -c 'import sss_sphere'.

# The interpreter: the user's -DPython3_EXECUTABLE, else the first python3 on PATH that
# imports numpy and pytest (the module returns numpy arrays; the tests run under pytest).
if(NOT DEFINED Python3_EXECUTABLE)
  string(REPLACE ":" ";" _sss_path "$ENV{PATH}")
  foreach(_sss_dir IN LISTS _sss_path)
    if(EXISTS "${_sss_dir}/python3")
      execute_process(COMMAND "${_sss_dir}/python3" -c "import numpy, pytest"
                      RESULT_VARIABLE _sss_status OUTPUT_QUIET ERROR_QUIET)
      if(_sss_status EQUAL 0)
        set(Python3_EXECUTABLE "${_sss_dir}/python3" CACHE FILEPATH "Python for sss_sphere")
        break()
      endif()
    endif()
  endforeach()
endif()
find_package(Python3 3.8 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)

# The static libraries it links are position-independent (CMAKE_POSITION_INDEPENDENT_CODE,
# top level).
pybind11_add_module(sss_sphere sss_sphere_module.cpp)
target_link_libraries(sss_sphere PRIVATE sss_cli)
target_link_options(sss_sphere PRIVATE -Wl,--exclude-libs,ALL)  # the libraries' symbols stay inside
target_compile_definitions(sss_sphere PRIVATE SSS_VERSION="${PROJECT_VERSION}")
set_target_properties(sss_sphere PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/python)

if(SSS_BUILD_TESTS)
  # The module against the command line, bit for bit: SSS_EXPLORER is the binary to compare.
  add_test(NAME python.sss_sphere
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/tests/python)
  set_tests_properties(python.sss_sphere PROPERTIES
    ENVIRONMENT "PYTHONPATH=${CMAKE_BINARY_DIR}/python;SSS_EXPLORER=$<TARGET_FILE:sss-explorer>"
    TIMEOUT 300)
endif()
