// The Catch2 runner. The tests link the rendering commands (sss_cli_gl) and hand them to the
// command line, as the binary does with the module it loads.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>

#include "cli/commands.h"

int main(int argc, char** argv) {
  sss::cli::use_rendering_commands(sss::cli::rendering_commands());
  return Catch::Session().run(argc, argv);
}
