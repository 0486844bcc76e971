// sss-explorer mc: Monte Carlo photon transport beside the exact sphere solution and the
// dipole, per ring of geodesic distance (pencil beam) or of the angle from the direction
// towards a distant light, as CSV.
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>

#include "monte_carlo.h"
#include "arguments.h"
#include "command_support.h"
#include "command_tables.h"
#include "commands.h"
#include "opencl_mc.h"
#include "parameter_error.h"

namespace sss::cli {

const char* const kMcHelp = R"(NAME
    sss-explorer mc - Monte Carlo photon transport beside the diffusion solutions

SYNOPSIS
    sss-explorer mc --sigma-s S --sigma-a A --radius R [--eta E] [--g G] --photons N
                    [--light pencil]
                    (--distances d1,d2,... | --samples N --max-distance D)
                    [--seed K] [--batches B] [--backend cpu|opencl] [--device N]
                    [--source point|beam] [--boundary extrapolated|robin]
                    [--single-scattering] [--diffusion classical|grosjean]
                    [--exitance flux|flux-fluence]
                    [--models pbd,burley,directional-dipole|all]
    sss-explorer mc ... --light directional (--angles a1,a2,... | --samples N)
                    [--ring-width W]

DESCRIPTION
    --light pencil (the default): a beam enters normally at the pole of a sphere of
    radius R (inf: the half-space). --light directional: a distant collimated light
    from +z; photons start at uniform points of the sphere's projected disk (radius R,
    finite), hit the sphere above them, and are reflected specularly (Fresnel,
    unpolarised, sampled) or refracted in (Snell). Inside, the first interaction is at
    an exponentially distributed depth.
    --sigma-s S is the reduced scattering coefficient sigma_s' (mm^-1), as in every
    command; with --g G (Henyey-Greenstein, in [0, 0.99], default 0 isotropic) the walk
    scatters with sigma_s = S/(1 - G). (Before issue #21, S meant sigma_s when --g was
    given.) The '# parameters' line gives sigma_s, g and sigma_s'. Absorption by weight,
    Fresnel reflection and total internal reflection at the boundary for eta = E
    (default 1.3), Russian roulette below weight 1e-4 (survival 0.1, unbiased).
    Philox4x32-10 random numbers keyed by --seed (default 1): a run is reproducible on
    either backend. Standard errors from --batches independent batches (default 10).

    Rings, pencil: with --samples N --max-distance D, N rings of width D/N; with
    --distances, rings around each distance, their edges halfway between neighbours.
    Rings, directional, in gamma, the angle between the exit's outward normal and the
    direction towards the light (0 faces it, 180 is the dark pole): ring i is
    [a_i - W/2, a_i + W/2] within [0, 180] degrees around each of --angles (increasing),
    or around N angles evenly spaced from 0 to 180 inclusive with --samples N (N >= 2);
    W = --ring-width, default 2 degrees. Rings overlap when W exceeds their spacing:
    an exit then counts in each.

    --source point|beam, --boundary extrapolated|robin, --single-scattering,
    --diffusion classical|grosjean and --exitance flux|flux-fluence choose
    the exact sphere solution in the `model` column, as for `profile`. The default, point/extrapolated,
    is the paper's: then `model` equals `exact`. --models adds the renderer models'
    columns (see `sss-explorer profile --help`), as the Monte Carlo measures them like
    `exact`: pencil, T0 alpha' times the column; directional, the `lit` command's B/E0.

OUTPUT
    CSV on stdout, '#' lines first: the command, the parameters (directional: the light
    and the ring width), the total diffuse reflectance, the absorbed fraction, the
    specular reflection at entry (pencil: exact; directional: sampled), the weight left
    at the interaction cap, their sum, the throughput, and the `model` column's model
    ('# model:'); fractions are of the incident power, under the directional light of
    the power on the projected disk (E0 pi R^2).
    Pencil columns: distance_mm (ring centre), mc and mc_stderr (exitance per unit area
    per unit incident power, mm^-2), exact and dipole (the diffusion solutions as the
    same quantity: T0 alpha' R with T0 the entry's Fresnel transmittance, averaged over
    the ring's area; empty where R < 1.01 z0 leaves the sphere solution undefined),
    model (the exact sphere solution of --source and --boundary, the same quantity).
    Directional columns: angle_deg (a_i), mc and mc_stderr (exitance per unit
    irradiance E0, dimensionless: the ring's weight over its area times pi R^2 over
    the photons), exact and dipole (B/E0 of the diffusion solutions under the distant
    light, averaged over the ring's area; empty where R < 1.01 z0), model (as exact,
    of --source and --boundary). Then one column per renderer model variant of --models
    ('# column' lines), the same quantity, empty where R < 1.01 z0.
    A progress bar goes to stderr when it is a terminal.
)";

namespace {

std::vector<double> ring_edges(const Arguments& a, double radius) {
  const bool by_list = a.has("distances"), by_samples = a.has("samples") || a.has("max-distance");
  if (by_list == by_samples)
    throw UsageError("give either --distances or --samples with --max-distance");
  std::vector<double> edges;
  if (by_samples) {
    const auto n = a.integer("samples");
    const auto d = a.number("max-distance");
    if (!n || !d) throw UsageError("--samples and --max-distance go together");
    if (*n < 1 || *n > 100000) throw ParameterError("samples", double(*n), "[1, 1e5]", "");
    require_in_range("max-distance", *d, 1e-6, std::isinf(radius) ? 1e6 : M_PI * radius, "mm");
    for (long long i = 0; i <= *n; ++i) edges.push_back(*d * double(i) / double(*n));
    return edges;
  }
  const std::vector<double> s = a.number_list("distances");
  if (s.size() < 2) throw UsageError("--distances needs at least two distances (rings lie between them)");
  for (std::size_t i = 1; i < s.size(); ++i)
    if (!(s[i] > s[i - 1])) throw ParameterError("distances", s[i], "increasing values", "mm");
  edges.push_back(std::max(0.0, s[0] - 0.5 * (s[1] - s[0])));
  for (std::size_t i = 0; i + 1 < s.size(); ++i) edges.push_back(0.5 * (s[i] + s[i + 1]));
  const double last = s.back() + 0.5 * (s.back() - s[s.size() - 2]);
  edges.push_back(std::isinf(radius) ? last : std::min(last, M_PI * radius));
  return edges;
}

// Directional rings: around each of --angles, or N angles from 0 to 180 inclusive.
std::vector<double> ring_angles(const Arguments& a) {
  if (a.has("distances") || a.has("max-distance"))
    throw UsageError("--light directional takes --angles or --samples, not --distances or --max-distance");
  if (a.has("angles") == a.has("samples")) throw UsageError("give either --angles or --samples");
  if (a.has("angles")) return a.number_list("angles");  // validate() checks range and order
  const long long n = *a.integer("samples");
  if (n < 2 || n > 100000) throw ParameterError("samples", double(n), "[2, 1e5] (0 and 180 degrees included)", "");
  std::vector<double> angles;
  for (long long i = 0; i < n; ++i) angles.push_back(180.0 * double(i) / double(n - 1));
  return angles;
}

std::string estimate(const McEstimate& e) {
  char b[96];
  std::snprintf(b, sizeof b, "%.6g +- %.2g", e.value, e.standard_error);
  return b;
}

}  // namespace

const std::vector<std::string>& mc_options() {
  static const std::vector<std::string> options = {
      "sigma-s", "sigma-a", "radius",     "eta",  "g",       "photons", "light",
      "distances", "samples", "max-distance", "angles", "ring-width", "seed", "batches",
      "backend", "device",  "source",     "boundary", "models",  "diffusion", "exitance",
      "env",     "env-rotation", "sh-order", "width", "height", "channel", "shape"};
  return options;
}

// --shape ellipsoid:A,B,C (mc_ellipsoid.cpp), with the walk's options parsed here.
CommandTable mc_ellipsoid_table(const std::vector<std::string>& args, const Arguments& a,
                                McOptions walk, const SphereModel& model,
                                const TableContext& context);

// --light environment (mc_environment.cpp), with the walk's options parsed here.
CommandTable mc_environment_table(const std::vector<std::string>& args, const Arguments& a,
                                  const TableContext& context, const McOptions& walk,
                                  const SphereModel& model,
                                  const std::vector<RendererColumn>& renderer);

CommandTable mc_table(const std::vector<std::string>& args, const Arguments& a,
                      const TableContext& context) {
  const SphereModel model = resolve_model(a);
  const std::vector<RendererColumn> renderer = resolve_renderer_columns(a);
  McOptions o;
  const bool shaped = a.has("shape");
  for (const char* required : {"sigma-s", "sigma-a", "radius", "photons"})
    if (!a.has(required) && !(shaped && std::string(required) == "radius"))
      throw UsageError(std::string("missing --") + required);
  o.sigma_s_per_mm = *a.number("sigma-s");
  o.sigma_a_per_mm = *a.number("sigma-a");
  o.radius_mm = a.number("radius").value_or(10);
  o.eta = a.number("eta").value_or(1.3);
  o.g = a.number("g").value_or(0.0);
  const double photons = *a.number("photons");
  if (!(photons >= 1 && photons <= 1e12 && photons == std::floor(photons)))
    throw ParameterError("photons", photons, "whole numbers in [1, 1e12]", "");
  o.photons = std::uint64_t(photons);
  const long long seed = a.integer("seed").value_or(1);
  if (seed < 0) throw ParameterError("seed", double(seed), "[0, 2^63)", "");
  o.seed = std::uint64_t(seed);
  o.batches = int(a.integer("batches").value_or(10));
  const std::string light = a.text("light").value_or("pencil");
  if (light != "pencil" && light != "directional" && light != "environment")
    throw UsageError("--light: '" + light + "' is not one of pencil, directional, environment");
  if (shaped) {
    if (!renderer.empty()) throw UsageError("--models are not computed with --shape yet");
    return mc_ellipsoid_table(args, a, o, model, context);
  }
  if (light == "environment") return mc_environment_table(args, a, context, o, model, renderer);
  for (const char* option : {"env", "env-rotation", "sh-order", "width", "height", "channel"})
    if (a.has(option))
      throw UsageError(std::string("--") + option + " goes with --light environment");
  const bool directional = light == "directional";
  if (directional && model.single_scattering)
    throw UsageError("--single-scattering: not computed under the distant light yet (issue "
                     "#21); it is a term of the pencil beam's profile (--light pencil)");
  if (directional) {
    o.light = McLight::directional;
    o.ring_angles_deg = ring_angles(a);
    o.ring_width_deg = a.number("ring-width").value_or(o.ring_width_deg);
  } else {
    if (a.has("angles") || a.has("ring-width"))
      throw UsageError("--angles and --ring-width go with --light directional");
    o.ring_edges_mm = ring_edges(a, o.radius_mm);
  }
  validate(o);
  const std::string backend = a.text("backend").value_or("cpu");
  if (backend != "cpu" && backend != "opencl")
    throw UsageError("--backend: '" + backend + "' is not one of cpu, opencl");
  std::unique_ptr<OpenClMonteCarlo> device;
  if (backend == "opencl") {
    std::string why;
    device = OpenClMonteCarlo::create(int(a.integer("device").value_or(-1)), &why);
    if (!device && context.log)
      *context.log << "sss-explorer mc: OpenCL unavailable (" << why << "); running on the CPU\n";
  }
  const auto start = std::chrono::steady_clock::now();
  const McProgress& progress = context.progress;
  // The OpenCL run checks `cancel` between launches, the CPU run between chunks of photons.
  auto run = [&]() -> McTally {
    if (!device) return mc_run_cpu(o, progress, context.cancel);
    try {
      return device->run(o, progress, context.cancel);
    } catch (const Cancelled&) {
      throw;
    } catch (const std::exception& e) {
      // A crash or a hang of the driver, or an OpenCL error mid-run: the whole run again on
      // the CPU, so that the numbers and the timing line are one backend's.
      if (context.log)
        *context.log << "sss-explorer mc: OpenCL failed (" << e.what() << "); running on the CPU instead\n";
      device.reset();
      return mc_run_cpu(o, progress, context.cancel);
    }
  };
  const McTally tally = run();
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  McResult r = mc_estimate(o, tally);
  const DiffusionRings d = diffusion_rings(o, model, renderer);

  CommandTable t;
  t.fell_back = backend == "opencl" && !device;
  t.add("command", "sss-explorer mc " + quote_command_line(args));
  std::ostringstream line;
  line << "sigma_s=" << format_number(o.sigma_s_per_mm / (1 - o.g)) << " mm^-1 (g=" << format_number(o.g)
       << ", sigma_s'=" << format_number(o.sigma_s_per_mm) << "), sigma_a="
       << format_number(o.sigma_a_per_mm) << " mm^-1, eta=" << format_number(o.eta)
       << ", radius=" << (std::isinf(o.radius_mm) ? std::string("inf") : format_number(o.radius_mm) + " mm")
       << ", photons=" << o.photons << ", seed=" << o.seed << ", batches=" << o.batches;
  t.add("parameters", line.str());
  std::ostringstream lines;
  write_model_line(model, lines);
  write_renderer_lines(renderer, lines);
  t.add_lines(lines.str());
  if (directional)
    t.add("light", "light: directional, from +z over the projected disk (E0 pi R^2); ring width = " +
                       format_number(o.ring_width_deg) +
                       " degrees: ring i is [a_i - w/2, a_i + w/2] within [0, 180] of gamma",
          {{"ring_width_deg", o.ring_width_deg}});
  auto values = [](const McEstimate& e) {
    return std::vector<std::pair<std::string, double>>{{"value", e.value},
                                                       {"stderr", e.standard_error}};
  };
  t.add("reflected", std::string("total diffuse reflectance (") +
                         (directional ? "fraction of the power on the disk" : "fraction of incident power") +
                         ") = " + estimate(r.reflected),
        values(r.reflected));
  t.add("absorbed", "absorbed fraction = " + estimate(r.absorbed), values(r.absorbed));
  t.add("specular",
        std::string("specular reflection at entry (Fresnel, ") +
            (directional ? "sampled) = " + estimate(r.specular) : "exact) = " + format_number(r.specular.value)),
        directional ? values(r.specular) : std::vector<std::pair<std::string, double>>{{"value", r.specular.value}});
  t.add("lost", "left inside at the interaction cap = " + estimate(r.lost), values(r.lost));
  char text[160];
  const double sum = r.reflected.value + r.absorbed.value + r.specular.value + r.lost.value;
  const double within = r.reflected.standard_error + r.absorbed.standard_error + r.specular.standard_error;
  std::snprintf(text, sizeof text, "%.6g (1 within %.2g)", sum, within);
  t.add("sum", std::string("reflected + absorbed + specular + lost = ") + text,
        {{"value", sum}, {"within", within}});
  add_mc_timing(t, device ? device->describe() : std::string("cpu"), seconds, o.photons);
  if (!d.note.empty()) t.add("note", d.note);

  // NaN (no sphere solution) is an empty cell.
  constexpr bool kNanEmpty = true;
  t.add_numbers(directional ? "angle_deg" : "distance_mm",
                directional ? r.ring_angle_deg : r.ring_centre_mm, kNanEmpty);
  add_mc_columns(t, "", r.exitance, kNanEmpty);
  t.add_numbers("exact", d.exact, kNanEmpty);
  t.add_numbers("dipole", d.dipole, kNanEmpty);
  t.add_numbers("model", d.model, kNanEmpty);
  for (std::size_t k = 0; k < renderer.size(); ++k)
    t.add_numbers(renderer_column_name(renderer[k]),
                  k < d.renderer.size() ? d.renderer[k].values
                                        : std::vector<double>(r.exitance.size(), NAN),
                  kNanEmpty);
  return t;
}

int run_mc(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  TableContext context;
  const bool tty = isatty(STDERR_FILENO);
  auto last = std::chrono::steady_clock::now();
  context.progress = [&](std::uint64_t done, std::uint64_t total) {
    const auto now = std::chrono::steady_clock::now();
    if (!tty || (now - last < std::chrono::milliseconds(200) && done < total)) return;
    last = now;
    const int width = 40, filled = int(width * double(done) / double(total));
    err << "\rmc [" << std::string(filled, '#') << std::string(width - filled, ' ') << "] "
        << done << "/" << total << " photons" << (done == total ? "\n" : "") << std::flush;
  };
  return run_table_command("mc", kMcHelp, mc_options(), mc_table, args, context, out, err);
}

}  // namespace sss::cli
