// The module lib/sss-explorer-gl.so: the rendering commands, for the sss-explorer binary to
// load on demand (main_command.cpp), so that the commands that only compute never map GL,
// OSMesa or LLVM.
#include <vector>

#include "commands.h"

extern "C" __attribute__((visibility("default"))) const std::vector<sss::cli::Command>*
sss_rendering_commands() {
  return &sss::cli::rendering_commands();
}
