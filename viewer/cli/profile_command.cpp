#include <chrono>
#include <cmath>
#include <cstdio>
#include <memory>
#include <sstream>
#include <utility>

#include "arguments.h"
#include "command_support.h"
#include "command_tables.h"
#include "commands.h"
#include "materials.h"
#include "opencl_series.h"
#include "series_summer.h"
#include "parameter_error.h"
#include "sphere_profile.h"

namespace sss::cli {

const char* const kProfileHelp = R"(NAME
    sss-explorer profile - reflectance against geodesic distance, exact and dipole

SYNOPSIS
    sss-explorer profile --sigma-s S --sigma-a A --radius R [--eta E] [--g G]
                         (--distances d1,d2,... | --samples N --max-distance D)
                         [--material NAME --channel r|g|b] [--tolerance T]
                         [--source point|beam] [--boundary extrapolated|robin]
                         [--single-scattering] [--diffusion classical|grosjean]
                         [--exitance flux|flux-fluence]
                         [--models pbd,burley,directional-dipole|all]
                         [--backend cpu|opencl] [--precision double|float]
                         [--device N]

OPTIONS
    --sigma-s S        reduced scattering coefficient sigma_s', mm^-1, in [0.01, 100]
    --sigma-a A        absorption coefficient sigma_a, mm^-1, in [0, 10] (0 allowed)
    --eta E            relative refractive index n_inside/n_outside, in [1, 2];
                       default 1.3
    --g G              Henyey-Greenstein anisotropy of the phase function, in [0, 0.99];
                       default 0. The diffusion models see only sigma_s' and are unchanged
                       by it; --single-scattering uses sigma_s = S/(1 - G) and the phase
    --radius R         sphere radius R0, mm, in [1.01 z0, 1e4] with z0 = 1/(S + A);
                       'inf' for the half-space (then exact = planar dipole for the
                       paper's model, and distances go up to 1e6 mm)
    --distances LIST   comma-separated geodesic distances from the entry point, mm,
                       each in [0, pi R0]
    --samples N        N evenly spaced distances from 0 to --max-distance (2 <= N <= 1e6);
                       with --source beam the first of them, s = 0, is left out (N - 1
                       rows, at the same distances as the point source's)
    --max-distance D   mm, in (0, pi R0]; below pi R0 with --source beam
    --material NAME    a measured material of Jensen et al. 2001 (case-insensitive):
                       Apple, Chicken1, Chicken2, Cream, Ketchup, Marble, Potato,
                       Skimmilk, Skin1, Skin2, Spectralon, Wholemilk. Sets S, A and E of
                       the --channel; explicit --sigma-s/--sigma-a/--eta override them.
    --channel C        r, g or b (default r), with --material
    --source M         the exact column's source: point (default, the paper's: one
                       source of strength alpha' at z0 = 1/sigma_t' under the entry
                       point) or beam (sources along the refracted ray, density
                       sigma_s' exp(-sigma_t' t) per unit power entering). The beam's
                       profile diverges where the ray enters and leaves, s = 0 and
                       s = pi R0: a listed distance there is refused
    --boundary B       the exact column's boundary condition: extrapolated (default, the
                       paper's: fluence 0 on R0 + zb, exitance -D dPhi/dr at R0) or robin
                       (the partial-current condition Phi + 2AD dPhi/dr = 0 on R0,
                       exitance Phi/(2A))
    --single-scattering
                       add to `exact` the single-scattering term in the sphere's exact
                       geometry: the beam along the diameter, its first interaction at
                       exp(-sigma_t t) (sigma_t = S/(1 - G) + A), the Henyey-Greenstein
                       phase with G, the straight path to the exit with its attenuation,
                       the exit's Fresnel transmittance and total internal reflection
                       (divided by alpha' like the column). It diverges at s = 0 and
                       s = pi R0, which are refused; with --samples, s = 0 is left out
    --diffusion D      the exact column's diffusion coefficient: classical (default, the
                       paper's: D = 1/(3 sigma_t')) or grosjean (D = (2 sigma_a +
                       sigma_s')/(3 sigma_t'^2), as photon beam diffusion [HCJ13]);
                       sigma_tr = sqrt(sigma_a/D) and zb = 2AD follow it. The dipole
                       columns keep the classical D
    --exitance X       the exact column's exitance: flux (default, the paper's: J =
                       -D dPhi/dr; robin Phi/(2A)) or flux-fluence ([HCJ13], pbrt-v4's cPhi
                       and cE: (1 - 2 C1)/4 Phi + (1 - 3 C2)/2 J at R0, C1 and C2 the
                       moments of the internal Fresnel reflectance, and the boundary's A =
                       (1 + 3 C2)/(1 - 2 C1) from the same moments instead of [JMLH01]'s Fdr
                       fit; on the robin boundary that exitance is Phi/(2A) itself)
    --against-best     also the '# against best' lines: how far the planar dipole and the
                       --models stay within 1, 5 and 10 % of the best model (beam/robin), on
                       at most 256 of the rows (one profile more); the '# against exact'
                       lines, for the exact column, are always printed
    --models LIST      renderer models to add as columns, comma-separated: pbd (photon
                       beam diffusion as pbrt-v4: columns pbd, multiple + single
                       scattering, and pbd_multiple), burley (Christensen-Burley
                       normalized diffusion: burley, searchlight fit in the mean free
                       path; burley_diffuse, the diffuse-surface fit Cycles uses;
                       burley_dmfp, in the diffuse mean free path), directional-dipole
                       (Frisvad et al. 2014, with the entry and exit normals), or all.
                       Planar models, evaluated at the chord |x_o - x_i| as renderers
                       do; each column is exitance per unit source power like `exact`
                       (the model's exitance per unit power entering over alpha'). burley
                       is inf at s = 0 (its 1/r)
    --backend B        where the series is summed: cpu (default) or opencl. If the
                       OpenCL device cannot be used (no platform, no such device, no
                       fp64 for double, a failed build) or its driver crashes or hangs
                       (it runs in a worker process, sss-opencl-worker; a call silent
                       for $SSS_OPENCL_WORKER_TIMEOUT_S, default 10 s, or 60 s in a
                       build, $SSS_OPENCL_BUILD_TIMEOUT_S, counts as hung), the CPU
                       path runs instead and a message on stderr says why
    --precision P      double (default) or float, for --backend opencl. float sums the
                       high orders in float and the low ones in double, so that float's
                       modelled rounding stays below 1e-10 of the peak
    --device N         OpenCL device index (see `sss-explorer devices`); default
                       $SSS_OPENCL_DEVICE, else 0
    --tolerance T      truncation tolerance relative to the profile's peak, in
                       [1e-16, 1e-2]; default 1e-16. The series stops when the bound on
                       its tail is below T times the peak.
    --help             this text

OUTPUT
    CSV on stdout. Lines starting with '#' carry metadata: the command, the resolved and
    derived parameters, the model ('# model:', when --source or --boundary is not the
    paper's), the number of series terms and the truncation bound. Columns:
      distance_mm     geodesic distance s = R0 theta from the entry point, mm
      exact           exact diffusion solution on the sphere, mm^-2 per unit power, of
                      the chosen --source and --boundary (the same quantity for each)
      dipole          the paper's dipole on the sphere (real source z0 under the entry
                      point, image z0 + 2 zb above it, 3-D distances), mm^-2
      planar_dipole   eq. (5) at rho = s (the half-space), mm^-2
      chord_dipole    eq. (5) at rho = chord |x_o - x_i| (renderer variant), mm^-2
      exact_error     estimated bound on |exact - true value|, mm^-2
      exact_status    ok, or below_error where exact does not exceed exact_error: there
                      rounding in the series dominates and only |R| <= exact_error is known
      then, with --models, one column per renderer model variant ('# column' lines say
      what each is), mm^-2
    Reflectances are per unit source power (the paper's convention); multiply by the
    reduced albedo for Jensen's R_d.

EXIT STATUS
    0 on success; 2 on invalid input, with a message on stderr naming the parameter, its
    value and the valid range, and nothing on stdout; 1 when the computation itself fails
    (the series did not converge within its term budget, memory, or stdout not writable).
)";

namespace {

struct ResolvedProfile {
  ResolvedMedium medium;
  std::vector<double> distances;
  ProfileOptions options;
  ResolvedBackend backend;
  std::vector<RendererColumn> renderer;
};

ResolvedProfile resolve(const Arguments& a) {
  ResolvedProfile r;
  r.medium = resolve_medium(a);
  r.backend = resolve_backend(a);
  if (const auto t = a.number("tolerance")) r.options.tolerance = *t;
  r.options.model = resolve_model(a);
  validate_options(r.options);
  r.renderer = resolve_renderer_columns(a);

  const bool listed = a.has("distances");
  const bool sampled = a.has("samples") || a.has("max-distance");
  if (listed == sampled)
    throw UsageError("give either --distances or --samples with --max-distance");
  if (listed) {
    r.distances = a.number_list("distances");
  } else {
    const auto n = a.integer("samples");
    const auto d = a.number("max-distance");
    if (!n || !d) throw UsageError("--samples and --max-distance go together");
    if (*n < 2 || *n > 1000000)
      throw ParameterError("samples", static_cast<double>(*n), "[2, 1000000]", "");
    const double limit = max_distance_mm(r.medium.radius_mm);
    // The beam and single scattering diverge where the ray leaves, s = pi R0.
    const bool diverges = diverges_at_ends(r.options.model);
    if (diverges && !(*d > 0 && *d < limit))
      throw ParameterError("max-distance", *d,
                           "(0, " + format_number(limit) + " mm) for " +
                               diverging_term(r.options.model),
                           "mm");
    if (!(*d > 0 && *d <= limit))
      throw ParameterError("max-distance", *d, "(0, " + format_number(limit) + " mm]", "mm");
    for (long long i = 0; i < *n; ++i)
      r.distances.push_back(i == *n - 1 ? *d : *d * static_cast<double>(i) /
                                                     static_cast<double>(*n - 1));
    // The beam's profile (and single scattering) diverges at s = 0: the grid keeps its
    // other distances, so that rows line up with the point source's.
    if (diverges) r.distances.erase(r.distances.begin());
  }
  return r;
}

// Takes the profile's columns over (a long profile's are megabytes).
CommandTable make_table(const std::vector<std::string>& args, const ResolvedProfile& r,
                        Profile&& p, std::vector<NamedColumn>&& renderer) {
  CommandTable t = table_head(
      "sss-explorer profile: exact diffusion solution on a sphere (arXiv 1010.2623)"
      " beside the dipole [JMLH01]",
      "profile", args, r.medium, p.quantities, r.options.model, r.renderer);
  t.add("units", "units: distance in mm; reflectance per unit source power in mm^-2 (paper eq. 5);"
                 " multiply by albedo for Jensen's R_d");
  std::ostringstream series;
  series << "series: summed on " << p.summed_on << "; coefficients in long double on the CPU; terms="
         << p.terms << ", truncation_bound=" << format_number(p.truncation_bound)
         << " mm^-2, tolerance=" << format_number(r.options.tolerance);
  if (r.options.model.source == SourceModel::beam &&
      r.options.model.boundary == BoundaryModel::robin &&
      r.options.tolerance < kBeamToleranceFloor)
    series << " (the robin beam's series stop at " << format_number(kBeamToleranceFloor)
           << "; truncation_bound is its estimate at the smallest distance)";
  series << ", converged=" << (p.converged ? "yes" : "NO");
  t.add("series", series.str());
  std::vector<std::string> status = add_below_error(t, p.exact, p.exact_error);
  t.add_numbers("distance_mm", std::move(p.distance_mm));
  t.add_numbers("exact", std::move(p.exact));
  t.add_numbers("dipole", std::move(p.dipole));
  t.add_numbers("planar_dipole", std::move(p.planar_dipole));
  t.add_numbers("chord_dipole", std::move(p.chord_dipole));
  t.add_numbers("exact_error", std::move(p.exact_error));
  t.add_texts("exact_status", std::move(status));
  for (NamedColumn& c : renderer) t.add_numbers(c.name, std::move(c.values));
  return t;
}

}  // namespace

const std::vector<std::string>& profile_options() {
  static const std::vector<std::string> options = {
      "sigma-s",  "sigma-a", "eta",     "radius",    "distances", "samples", "max-distance",
      "material", "channel", "backend", "precision", "device",    "tolerance",
      "source",   "boundary", "models",  "g",          "diffusion", "exitance"};
  return options;
}

CommandTable profile_table(const std::vector<std::string>& args, const Arguments& a,
                           const TableContext& context) {
  ResolvedProfile r = resolve(a);
  r.options.cancel = context.cancel;
  const auto summer = choose_summer("profile", r.backend, context);
  Profile p = std::move(sphere_profiles({r.medium.medium}, r.medium.radius_mm, r.distances,
                                        r.options, summer.get())
                            .front());
  if (!p.converged)
    throw ComputationError("the series did not converge within " + std::to_string(p.terms) +
                           " terms (tail bound " + format_number(p.truncation_bound) +
                           " mm^-2)");
  std::vector<NamedColumn> renderer =
      renderer_pencil_columns(r.medium.medium, r.medium.radius_mm, r.distances, r.renderer);
  // What the scene needs (issue #24): how far each simpler model stays near the exact one.
  std::vector<std::string> needs;
  needs.push_back(agreement_text("planar_dipole", p.distance_mm, p.planar_dipole, p.exact, p.exact_error, "s", " mm"));
  needs.push_back(agreement_text("dipole", p.distance_mm, p.dipole, p.exact, p.exact_error, "s", " mm"));
  for (std::size_t k = 0; k < renderer.size(); ++k)
    needs.push_back(agreement_text(renderer[k].name, p.distance_mm, renderer[k].values, p.exact, p.exact_error,
                                   "s", " mm"));
  // And against the best model (sphere_model.h) when the exact column is another one.
  std::vector<std::string> needs_best;
  const SphereModel best = preset_model(ModelPreset::best);
  if (a.has("against-best") && r.options.model != best && r.medium.radius_mm < INFINITY) {
    ProfileOptions o = r.options;
    o.model = best;
    // The beam diverges at s = 0 and π R0: those rows aside. At most 256 rows, evenly
    // spread: the comparison costs a profile of its own, which a long table should not pay
    // in full (the positions it gives are then those rows').
    std::vector<std::size_t> all;
    for (std::size_t i = 0; i < r.distances.size(); ++i)
      if (r.distances[i] > 0 && r.distances[i] < M_PI * r.medium.radius_mm) all.push_back(i);
    std::vector<std::size_t> keep;
    const std::size_t stride = std::max<std::size_t>(1, (all.size() + 255) / 256);
    for (std::size_t k = 0; k < all.size(); k += stride) keep.push_back(all[k]);
    auto pick = [&](const std::vector<double>& v) {
      std::vector<double> out;
      for (std::size_t i : keep) out.push_back(v[i]);
      return out;
    };
    if (!keep.empty()) {
      const Profile b = sphere_profiles({r.medium.medium}, r.medium.radius_mm, pick(r.distances), o).front();
      needs_best.push_back(agreement_text("planar_dipole", b.distance_mm, pick(p.planar_dipole), b.exact,
                                          b.exact_error, "s", " mm"));
      for (const NamedColumn& n : renderer)
        needs_best.push_back(agreement_text(n.name, b.distance_mm, pick(n.values), b.exact, b.exact_error, "s", " mm"));
    }
  }
  CommandTable t = make_table(args, r, std::move(p), std::move(renderer));
  for (std::size_t k = 0; k < needs.size(); ++k)
    t.add("needs " + std::to_string(k), "against exact, " + needs[k]);
  for (std::size_t k = 0; k < needs_best.size(); ++k)
    t.add("needs best " + std::to_string(k), "against best (beam/robin)" +
                                                 std::string(r.distances.size() > 256 ? ", on 256 of the rows" : "") +
                                                 ", " + needs_best[k]);
  t.fell_back = r.backend.backend == "opencl" && !summer;
  return t;
}

int run_profile(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return run_table_command("profile", kProfileHelp, profile_options(), profile_table, args, {}, out, err);
}

}  // namespace sss::cli
