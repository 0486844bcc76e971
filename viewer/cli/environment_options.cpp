#include "environment_options.h"

#include <algorithm>
#include <cmath>

#include "arguments.h"
#include "environment_file.h"
#include "parameter_error.h"

namespace sss::cli {

ResolvedEnvironment resolve_environment(const Arguments& a) {
  ResolvedEnvironment r;
  long long order = 24;
  if (const auto l = a.integer("sh-order")) {
    if (*l < 0 || *l > 64) throw ParameterError("sh-order", static_cast<double>(*l), "[0, 64]", "");
    order = *l;
  }
  const auto spec = a.text("env");
  if (!spec || spec->empty())
    throw UsageError(std::string("missing --env SPEC (") + environment_spec_help() + ")");
  r.spec = *spec;
  if (const auto rot = a.number("env-rotation")) {
    require_in_range("env-rotation", *rot, -360.0, 360.0, "deg");
    r.rotation_deg = *rot;
  }
  try {
    r.environment = load_environment(*spec, static_cast<int>(order));
  } catch (const EnvironmentError& e) {
    throw UsageError(e.what());
  }
  if (r.rotation_deg != 0) rotate_environment(r.environment, r.rotation_deg);
  return r;
}

}  // namespace sss::cli
