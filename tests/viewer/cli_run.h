// The command line run in-process, as the tests call it: status, stdout and stderr.
#pragma once

#include <sstream>
#include <string>
#include <vector>

#include "cli/commands.h"

namespace sss::testing {

struct Run {
  int status;
  std::string out, err;
};

inline Run run_cli(const std::vector<std::string>& args) {
  std::ostringstream out, err;
  const int status = cli::run(args, out, err);
  return {status, out.str(), err.str()};
}

// `command` followed by `args`.
inline Run run_command(const std::string& command, std::vector<std::string> args) {
  args.insert(args.begin(), command);
  return run_cli(args);
}

}  // namespace sss::testing
