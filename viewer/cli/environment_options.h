// What `env`, `mc --light environment` and `render --env` share (issue #22): the --env,
// --env-rotation and --sh-order options (the columns: environment_columns.h).
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "environment_columns.h"

namespace sss::cli {

class Arguments;

struct ResolvedEnvironment {
  Environment environment;
  std::string spec;
  double rotation_deg = 0;
};
// UsageError for a bad spec or file (the message names it), ParameterError for the numbers.
ResolvedEnvironment resolve_environment(const Arguments& a);

}  // namespace sss::cli
