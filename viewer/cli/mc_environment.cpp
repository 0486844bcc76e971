// mc --light environment (issue #22): photon transport under an environment, beside the
// diffusion columns of `env` averaged over the same patches of normals.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "arguments.h"
#include "command_support.h"
#include "command_tables.h"
#include "environment_options.h"
#include "monte_carlo_environment.h"
#include "parameter_error.h"

namespace sss::cli {

CommandTable mc_environment_table(const std::vector<std::string>& args, const Arguments& a,
                                  const TableContext& context, const McOptions& walk,
                                  const SphereModel& model,
                                  const std::vector<RendererColumn>& renderer) {
  for (const char* other : {"distances", "samples", "max-distance", "angles", "ring-width"})
    if (a.has(other))
      throw UsageError(std::string("--") + other +
                       " is not for --light environment (its patches are --width x --height)");
  if (model.single_scattering)
    throw UsageError("--single-scattering: not computed under a distant light yet (issue #21)");
  if (a.text("backend").value_or("cpu") != "cpu")
    throw UsageError("--light environment runs on the CPU only (--backend cpu)");
  McEnvironmentOptions o;
  o.walk = walk;
  const ResolvedEnvironment env = resolve_environment(a);
  o.environment = env.environment;
  o.channel = static_cast<std::size_t>(channel_index(a.text("channel").value_or("r")));
  for (auto [name, field] : {std::pair<const char*, std::size_t*>{"width", &o.width},
                             {"height", &o.height}})
    if (const auto v = a.integer(name)) {
      if (*v < 1 || *v > 1024) throw ParameterError(name, double(*v), "[1, 1024]", "");
      *field = static_cast<std::size_t>(*v);
    }
  const auto start = std::chrono::steady_clock::now();
  McEnvironmentResult r;
  try {
    r = mc_environment_cpu(o, context.progress, context.cancel);
  } catch (const EnvironmentError& e) {
    throw UsageError(e.what());
  }
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const Medium medium{walk.sigma_s_per_mm, walk.sigma_a_per_mm, walk.eta, walk.g};
  LitOptions paper, chosen;
  chosen.model = model;
  const EnvironmentMap d = patch_averaged_map(
      o.environment, o.channel, lit_zonal_columns(medium, walk.radius_mm, paper, renderer),
      o.width, o.height);
  const EnvironmentMap m =
      model == SphereModel{} ? d
                             : patch_averaged_map(o.environment, o.channel,
                                                  lit_zonal_columns(medium, walk.radius_mm, chosen, {}),
                                                  o.width, o.height);

  CommandTable t;
  t.add("command", "sss-explorer mc " + quote_command_line(args));
  std::ostringstream line;
  line << "sigma_s=" << format_number(walk.sigma_s_per_mm / (1 - walk.g)) << " mm^-1 (g="
       << format_number(walk.g) << ", sigma_s'=" << format_number(walk.sigma_s_per_mm)
       << "), sigma_a=" << format_number(walk.sigma_a_per_mm) << " mm^-1, eta="
       << format_number(walk.eta) << ", radius=" << format_number(walk.radius_mm)
       << " mm, photons=" << walk.photons << ", seed=" << walk.seed << ", batches=" << walk.batches;
  t.add("parameters", line.str());
  std::ostringstream lines;
  write_model_line(model, lines);
  write_renderer_lines(renderer, lines);
  t.add_lines(lines.str());
  t.add("light", "light: environment " + o.environment.description + "; channel " +
                     std::string(1, "rgb"[o.channel]) +
                     (env.rotation_deg != 0 ? "; rotated " + format_number(env.rotation_deg) +
                                                  " deg about +z"
                                            : "") +
                     "; each photon's light direction drawn from it (suns by irradiance, the "
                     "smooth part by |L| on 128x64 cells, weighted L/p)");
  t.add("patches", "patches: " + std::to_string(o.width) + "x" + std::to_string(o.height) +
                       " of normals, centres theta = (j + 1/2) 180/H, phi = -180 + (i + 1/2) "
                       "360/W; the diffusion columns averaged over each (4x4 sub-pixels)");
  char text[160];
  std::snprintf(text, sizeof text, "%.6g +- %.2g", r.reflected.value, r.reflected.standard_error);
  t.add("reflected", std::string("diffusely reflected fraction of the power on the sphere = ") + text,
        {{"value", r.reflected.value}, {"stderr", r.reflected.standard_error}});
  add_mc_timing(t, "cpu", seconds, walk.photons);
  t.add_numbers("theta_deg", r.theta_deg);
  t.add_numbers("phi_deg", r.phi_deg);
  add_mc_columns(t, "", r.exitance);
  t.add_numbers("exact", d.values[0]);
  t.add_numbers("dipole", d.values[1]);
  t.add_numbers("local", d.values[2]);
  t.add_numbers("wrap", d.values[3]);
  t.add_numbers("model", m.values[0]);
  for (std::size_t k = 4; k < d.names.size(); ++k) t.add_numbers(d.names[k], d.values[k]);
  return t;
}

}  // namespace sss::cli
