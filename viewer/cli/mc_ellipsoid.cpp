// mc --shape ellipsoid:A,B,C (issue #23): photon transport in an ellipsoid under the pencil
// beam at the pole (0, 0, C), by rings of section arc length in sectors of direction,
// beside the curvature rules a renderer could use: the planar profile, the sphere profile at
// the mean curvature, and at the normal curvature along each sector's direction.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "arguments.h"
#include "command_support.h"
#include "command_tables.h"
#include "lighting/distant_light.h"
#include "monte_carlo_ellipsoid.h"
#include "opencl_mc.h"
#include "sphere_series.h"
#include "parameter_error.h"

namespace sss::cli {

Ellipsoid parse_ellipsoid(const std::string& spec) {
  const std::string prefix = "ellipsoid:";
  if (spec.rfind(prefix, 0) != 0)
    throw UsageError("--shape: '" + spec + "' is not ellipsoid:A,B,C (semi-axes in mm)");
  std::vector<double> v;
  std::stringstream in(spec.substr(prefix.size()));
  for (std::string part; std::getline(in, part, ',');) {
    char* end = nullptr;
    const double x = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(x))
      throw UsageError("--shape: '" + part + "' in '" + spec + "' is not a number");
    v.push_back(x);
  }
  if (v.size() != 3) throw UsageError("--shape: '" + spec + "' needs three semi-axes A,B,C");
  for (int k = 0; k < 3; ++k) require_in_range("shape", v[k], 0.1, 1e4, "mm");
  return {v[0], v[1], v[2]};
}

// The walk on the chosen backend (--backend opencl: the kernel's photons tallied here in
// photon order; a device that is missing or fails falls back to the CPU, saying why on the
// log), and which ran it.
McEllipsoidResult run_ellipsoid(const McEllipsoidOptions& o, const Arguments& a,
                                const TableContext& context, std::string* ran_on) {
  const std::string backend = a.text("backend").value_or("cpu");
  if (backend != "cpu" && backend != "opencl")
    throw UsageError("--backend: '" + backend + "' is not one of cpu, opencl");
  *ran_on = "cpu";
  if (backend == "opencl") {
    std::string why;
    auto device = OpenClMonteCarlo::create(int(a.integer("device").value_or(-1)), &why);
    if (device) {
      try {
        EllipsoidTally tally(o);
        device->trace(tally.setup(), o.walk.first_photon, o.walk.photons,
                      [&](const sss_mc_photon& p, std::uint64_t id) { tally.add(p, id); },
                      context.progress, context.cancel);
        *ran_on = device->describe();
        return tally.result();
      } catch (const Cancelled&) {
        throw;
      } catch (const std::exception& e) {
        why = std::string("OpenCL failed (") + e.what() + ")";
      }
    }
    if (context.log) *context.log << "sss-explorer mc: " << why << "; running on the CPU\n";
  }
  return mc_ellipsoid_cpu(o, context.progress, context.cancel);
}

// Under the distant light from +z: rings of γ in the two principal sections, beside the
// lit sphere at the curvature each rule gives at the ring's point (lit at its centre angle).
CommandTable mc_ellipsoid_lit_table(const std::vector<std::string>& args, const Arguments& a,
                                    McOptions walk, const SphereModel& model,
                                    const TableContext& context) {
  McEllipsoidOptions o;
  o.shape = parse_ellipsoid(*a.text("shape"));
  o.walk = walk;
  o.walk.light = McLight::directional;
  o.sector_deg = {0, 90};
  if (a.has("angles") == a.has("samples")) throw UsageError("give either --angles or --samples");
  if (a.has("angles")) {
    o.walk.ring_angles_deg = a.number_list("angles");
  } else {
    const long long n = *a.integer("samples");
    if (n < 2 || n > 1000) throw ParameterError("samples", double(n), "[2, 1000]", "");
    for (long long i = 0; i < n; ++i) o.walk.ring_angles_deg.push_back(180.0 * double(i) / double(n - 1));
  }
  o.walk.ring_width_deg = a.number("ring-width").value_or(4.0);
  const auto start = std::chrono::steady_clock::now();
  std::string ran_on;
  const McEllipsoidResult r = run_ellipsoid(o, a, context, &ran_on);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const EllipsoidRules rules = ellipsoid_rules(o, model);
  CommandTable t;
  t.add("command", "sss-explorer mc " + quote_command_line(args));
  t.add("parameters", "sigma_s'=" + format_number(walk.sigma_s_per_mm) + " mm^-1, sigma_a=" +
                          format_number(walk.sigma_a_per_mm) + " mm^-1, eta=" + format_number(walk.eta) +
                          ", g=" + format_number(walk.g) + ", shape=ellipsoid:" + format_number(o.shape.a) +
                          "," + format_number(o.shape.b) + "," + format_number(o.shape.c) +
                          ", photons=" + std::to_string(walk.photons) + ", seed=" + std::to_string(walk.seed));
  std::ostringstream lines;
  write_model_line(model, lines);
  t.add_lines(lines.str());
  t.add("light", "light: directional from +z over the projected ellipse (E0 pi A B); rings of gamma "
                 "(the exit normal's angle to +z) +-" + format_number(0.5 * o.walk.ring_width_deg) +
                 " deg in the principal sections (normal azimuth folded into [0, 90], within 15 deg of "
                 "0: along x, or 90: along y); B/E0 per unit area");
  t.add("rules", "rules, lit at the ring's centre angle on the sphere of the curvature at the point "
                 "whose normal is there: planar = the flat surface; mean = (kappa_section + "
                 "kappa_across)/2; directional = kappa_section, along the light's gradient");
  add_mc_timing(t, ran_on, seconds, walk.photons);
  constexpr bool kNanEmpty = true;
  t.add_numbers("angle_deg", r.ring_centre_mm);
  t.add_numbers("planar", rules.planar, kNanEmpty);
  for (std::size_t k = 0; k < o.sector_deg.size(); ++k) {
    const std::string phi = format_number(o.sector_deg[k]);
    add_mc_columns(t, "_" + phi, r.exitance[k]);
    t.add_numbers("mean_" + phi, rules.mean[k], kNanEmpty);
    t.add_numbers("directional_" + phi, rules.directional[k], kNanEmpty);
  }
  return t;
}

CommandTable mc_ellipsoid_table(const std::vector<std::string>& args, const Arguments& a,
                                McOptions walk, const SphereModel& model,
                                const TableContext& context) {
  if (a.has("radius")) throw UsageError("--radius is not for --shape (the semi-axes set the size)");
  const std::string light = a.text("light").value_or("pencil");
  if (light != "pencil" && light != "directional")
    throw UsageError("--shape: --light pencil or directional");
  if (light == "directional") return mc_ellipsoid_lit_table(args, a, walk, model, context);
  if (model.single_scattering) throw UsageError("--single-scattering is not computed with --shape");
  McEllipsoidOptions o;
  o.shape = parse_ellipsoid(*a.text("shape"));
  o.walk = walk;
  const auto n = a.integer("samples");
  const auto d = a.number("max-distance");
  if (!n || !d) throw UsageError("--shape takes --samples N --max-distance D (rings of arc length)");
  if (*n < 1 || *n > 10000) throw ParameterError("samples", double(*n), "[1, 1e4]", "");
  for (long long i = 0; i <= *n; ++i) o.walk.ring_edges_mm.push_back(*d * double(i) / double(*n));
  const auto start = std::chrono::steady_clock::now();
  std::string ran_on;
  const McEllipsoidResult r = run_ellipsoid(o, a, context, &ran_on);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const EllipsoidRules rules = ellipsoid_rules(o, model);
  const double k1 = o.shape.kappa1(), k2 = o.shape.kappa2(), mean = 0.5 * (k1 + k2);
  CommandTable t;
  t.add("command", "sss-explorer mc " + quote_command_line(args));
  std::ostringstream line;
  line << "sigma_s=" << format_number(walk.sigma_s_per_mm / (1 - walk.g)) << " mm^-1 (g="
       << format_number(walk.g) << ", sigma_s'=" << format_number(walk.sigma_s_per_mm)
       << "), sigma_a=" << format_number(walk.sigma_a_per_mm) << " mm^-1, eta="
       << format_number(walk.eta) << ", shape=ellipsoid:" << format_number(o.shape.a) << ","
       << format_number(o.shape.b) << "," << format_number(o.shape.c) << ", photons="
       << walk.photons << ", seed=" << walk.seed << ", batches=" << walk.batches;
  t.add("parameters", line.str());
  std::ostringstream lines;
  write_model_line(model, lines);
  t.add_lines(lines.str());
  t.add("curvature", "curvature at the pole: kappa1=" + format_number(k1) + " mm^-1 (along x), kappa2=" +
                         format_number(k2) + " mm^-1 (along y), mean H=" + format_number(mean) +
                         " mm^-1");
  t.add("rings", "rings: s, the arc length from the pole along the plane section through the z "
                 "axis at the exit's azimuth; sectors of the azimuth folded into [0, 90] deg, +-15 deg "
                 "about 0 (x, kappa1), 45 and 90 (y, kappa2); per unit area and unit incident power");
  t.add("rules", "rules: planar = the model on the half-space; mean = on the sphere of radius 1/H; "
                 "directional_<phi> = on the sphere of radius 1/kappa(phi), kappa(phi) = kappa1 cos^2 "
                 "phi + kappa2 sin^2 phi (Euler); first_order_<phi> = planar x (1 + (H A(s) + Delta "
                 "cos 2phi B(s))/J0(s)), the paper's model to first order in curvature");
  char text[160];
  std::snprintf(text, sizeof text, "%.6g +- %.2g", r.reflected.value, r.reflected.standard_error);
  t.add("reflected", std::string("total diffuse reflectance = ") + text,
        {{"value", r.reflected.value}, {"stderr", r.reflected.standard_error}});
  add_mc_timing(t, ran_on, seconds, walk.photons);
  constexpr bool kNanEmpty = true;
  t.add_numbers("distance_mm", r.ring_centre_mm);
  t.add_numbers("planar", rules.planar, kNanEmpty);
  t.add_numbers("mean", rules.mean[0], kNanEmpty);
  for (std::size_t k = 0; k < o.sector_deg.size(); ++k) {
    const std::string phi = format_number(o.sector_deg[k]);
    add_mc_columns(t, "_" + phi, r.exitance[k]);
    t.add_numbers("directional_" + phi, rules.directional[k], kNanEmpty);
    t.add_numbers("first_order_" + phi, rules.first_order[k], kNanEmpty);
  }
  return t;
}

}  // namespace sss::cli
