# Writes OUTPUT: a C++ file defining `const char* const VARIABLE` holding SOURCE with each
# `#include "name.h"` replaced by the file from INCLUDE_DIRS, so the kernel is one string
# and the device compiler needs no include path. Run at build time (add_custom_command),
# so an edit to the .cl or a shared header rebuilds.
file(READ "${SOURCE}" text)
string(REGEX MATCHALL "#include \"[A-Za-z0-9_]+\\.h\"" includes "${text}")
foreach(line IN LISTS includes)
  string(REGEX REPLACE "#include \"([A-Za-z0-9_]+\\.h)\"" "\\1" name "${line}")
  set(found "")
  foreach(dir IN LISTS INCLUDE_DIRS)
    if(NOT found AND EXISTS "${dir}/${name}")
      set(found "${dir}/${name}")
    endif()
  endforeach()
  if(NOT found)
    message(FATAL_ERROR "embed: ${name} not found in ${INCLUDE_DIRS}")
  endif()
  file(READ "${found}" header)
  string(REPLACE "${line}" "/* ---- ${name} ---- */\n${header}" text "${text}")
endforeach()
# Written every time this runs (only when an input changed), so its timestamp is fresh.
file(WRITE "${OUTPUT}" "// Generated from ${SOURCE}; do not edit.\n"
  "extern const char* const ${VARIABLE};\n"
  "const char* const ${VARIABLE} = R\"sss_kernel(${text})sss_kernel\";\n")
