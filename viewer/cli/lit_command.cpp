// sss-explorer lit: the sphere under a distant light, B(γ)/E0 against the angle from the
// light, exact beside the dipoles and the flat-surface value, as CSV.
#include <algorithm>
#include <chrono>
#include <sstream>

#include "arguments.h"
#include "command_support.h"
#include "command_tables.h"
#include "commands.h"
#include "lighting/distant_light.h"
#include "parameter_error.h"

namespace sss::cli {

const char* const kLitHelp = R"(NAME
    sss-explorer lit - a sphere under a distant light: exitance against the angle from it

SYNOPSIS
    sss-explorer lit --sigma-s S --sigma-a A --radius R [--eta E] [--g G]
                     (--angles a1,a2,... | --samples N)
                     [--material NAME --channel r|g|b] [--tolerance T]
                     [--source point|beam] [--boundary extrapolated|robin]
                     [--diffusion classical|grosjean] [--exitance flux|flux-fluence]
                     [--models pbd,burley,directional-dipole|all]
                     [--pbd-depth converged|pbrt]
                     [--backend cpu|opencl] [--precision double|float] [--device N]

DESCRIPTION
    A sphere of radius R lit by a distant collimated light of irradiance E0 (on a plane
    facing the light). Power enters at a surface point at E0 max(mu, 0) Ft(eta, mu) per
    unit area (mu the cosine between its normal and the light, Ft the exact unpolarised
    Fresnel transmittance from air into eta), as a diffusion source of strength alpha'
    at depth z0 under it, as for the pencil beam. At the exit point x_o,
        B(gamma)/E0 = alpha' R0^2 Int R(theta(x_i, x_o)) Ft(mu_i) max(mu_i, 0) dOmega_i
    with R the per-unit-source kernel of `sss-explorer profile` and gamma the angle
    between x_o's normal and the direction towards the light: 0 faces the light, 90 is
    the terminator, 180 the dark pole. --source beam puts the entering power on sources
    along each refracted ray instead of at z0, and --boundary robin changes the exact
    kernel's boundary condition; the dipoles and `local` stay the paper's.

    Every column but `local` is a zonal convolution on the sphere, integrated by
    Funk-Hecke: the kernel's Legendre coefficients (the point source's straight from
    its Bessel series, free term included; the dipoles' by the addition theorem) times
    the moments of the clamped, Fresnel-weighted cosine, then one Legendre sum per
    angle. The beam source's coefficients come from a quadrature over the refracted
    rays; its terms fall only like m^-3.5, so it stops where the sum of all the rest is
    about 1e-5 of the peak (at most 1024 orders), and exact_error is the rest at each
    angle, estimated from the partial sums (~1e-9 of the peak away from the
    terminator). Where a dipole's series bound exceeds --tolerance of its value (the deep
    shadow), it is integrated in angle space by Gauss-Kronrod instead.

OPTIONS
    --sigma-s, --sigma-a, --eta, --g, --radius, --material, --channel
                       as for `sss-explorer profile` (radius 'inf': the flat surface,
                       where every column is `local`, but for another --source or
                       --boundary exact is that model's flat surface)
    --angles LIST      comma-separated angles gamma, degrees, each in [0, 180]
    --samples N        N evenly spaced angles from 0 to 180 (2 <= N <= 100000)
    --tolerance T      relative accuracy where B is at least 1e-3 of its peak, in
                       [1e-12, 1e-3]; default 1e-7 (the absolute target is T x 1e-3 of
                       the flat surface's peak)
    --source M         the exact column's source, point (default) or beam, as for
                       `profile`
    --boundary B       the exact column's boundary, extrapolated (default) or robin, as
                       for `profile`
    --diffusion D      the exact column's diffusion coefficient, classical (default) or
                       grosjean, and --exitance X, flux (default) or flux-fluence, as for
                       `profile`. (--single-scattering, a term of
                       `profile`, is not computed under the distant light yet: refused)
    --models LIST      renderer models to add as columns, as for `profile`: each planar
                       model's exitance per unit power entering, integrated over the lit
                       entry points, R0^2 Int E(x_i, w_i; x_o) Ft(mu_i) max(mu_i, 0)
                       dOmega_i, at the chord; pbd in the oblique-incidence form of
                       Habel et al. 2013 and directional-dipole with each entry point's
                       refracted direction; to --tolerance (at least 1e-6) where B is at
                       least 1e-3 of the flat surface's peak
    --pbd-depth RULE   pbd's integral along the refracted beam: converged (default, the
                       integral itself to ~1e-8, 24-100 nodes) or pbrt (pbrt-v4's 100
                       midpoint samples of the exponential depth distribution, as
                       `profile` evaluates pbd; 1e-4 to 1e-3 off the integral and ~1.4x
                       slower here)
    --backend, --precision, --device
                       where the correction series is summed, as for `profile`
    --help             this text

OUTPUT
    CSV on stdout, '#' lines first: the command, the parameters, the model ('# model:',
    when --source or --boundary is not the paper's), the light, the units, the series.
    Columns:
      angle_deg     gamma, degrees
      exact         B/E0 with the exact sphere kernel of the chosen --source and
                    --boundary
      dipole        B/E0 with the paper's dipole on the sphere (3-D distances)
      chord_dipole  B/E0 with the planar dipole at the chord distance (renderers)
      local         Ft(cos gamma) max(cos gamma, 0) x Jensen's total diffuse reflectance
                    of the half-space: the flat-surface value, with no spread
      exact_error   estimated bound on |exact - true value|
      exact_status  ok, or below_error where exact does not exceed exact_error
      then, with --models, one column per renderer model variant ('# column' lines)
    All are exitance per unit irradiance, dimensionless, with alpha' and the entry's
    Fresnel transmittance included and no exit factor (the radiance of a Lambertian
    exit is B E0 / pi).

EXIT STATUS
    0 on success; 2 on invalid input, with a message on stderr naming the parameter, its
    value and the valid range, and nothing on stdout; 1 when the computation fails.
)";

namespace {

struct ResolvedLit {
  ResolvedMedium medium;
  std::vector<double> angles;
  LitOptions options;
  ResolvedBackend backend;
  std::vector<RendererColumn> renderer;
  PbdDepthRule pbd_depth = PbdDepthRule::converged;
};

ResolvedLit resolve(const Arguments& a) {
  ResolvedLit r;
  r.medium = resolve_medium(a);
  r.backend = resolve_backend(a);
  if (const auto t = a.number("tolerance")) r.options.tolerance = *t;
  require_in_range("tolerance", r.options.tolerance, 1e-12, 1e-3, "");
  r.options.model = resolve_model(a);
  r.renderer = resolve_renderer_columns(a);
  if (const auto rule = a.text("pbd-depth")) {
    if (*rule == "pbrt") {
      r.pbd_depth = PbdDepthRule::pbrt;
    } else if (*rule != "converged") {
      throw UsageError("--pbd-depth: '" + *rule + "' is not one of converged, pbrt");
    }
  }
  const bool listed = a.has("angles"), sampled = a.has("samples");
  if (listed == sampled) throw UsageError("give either --angles or --samples");
  if (listed) {
    r.angles = a.number_list("angles");
    for (double g : r.angles) require_in_range("angle", g, 0.0, 180.0, "deg");
  } else {
    const auto n = *a.integer("samples");
    if (n < 2 || n > 100000)
      throw ParameterError("samples", static_cast<double>(n), "[2, 100000]", "");
    for (long long i = 0; i < n; ++i)
      r.angles.push_back(i == n - 1 ? 180.0 : 180.0 * static_cast<double>(i) / double(n - 1));
  }
  return r;
}

CommandTable make_table(const std::vector<std::string>& args, const ResolvedLit& r,
                        const LitProfile& p, const std::vector<NamedColumn>& renderer) {
  CommandTable t = table_head(
      "sss-explorer lit: a sphere under a distant light, the exact diffusion solution"
      " (arXiv 1010.2623) beside the dipole [JMLH01]",
      "lit", args, r.medium, p.quantities, r.options.model, r.renderer);
  t.add("light", "light: distant and collimated; angle_deg = gamma between the surface normal and"
                 " the direction towards the light (0 faces it, 90 terminator, 180 dark pole)");
  t.add("units", "units: B/E0, exitance per unit irradiance on a plane facing the light,"
                 " dimensionless; alpha' and the entry's exact Fresnel transmittance included, no"
                 " exit factor");
  t.add("series", "series: correction summed on " + p.summed_on + "; terms=" +
                      std::to_string(p.terms) + ", tolerance=" +
                      format_number(r.options.tolerance) +
                      " (relative, where B >= 1e-3 of its peak)");
  for (RendererColumn c : r.renderer)
    if (model_of(c) == RendererModel::pbd) {
      t.add("pbd_depth", r.pbd_depth == PbdDepthRule::pbrt
                             ? "pbd_depth: pbrt (100 midpoint samples along the beam, as pbrt-v4)"
                             : "pbd_depth: converged (the integral along the beam; --pbd-depth "
                               "pbrt for pbrt-v4's 100 samples)");
      break;
    }
  std::vector<std::string> status = add_below_error(t, p.exact, p.exact_error);
  t.add_numbers("angle_deg", p.angle_deg);
  t.add_numbers("exact", p.exact);
  t.add_numbers("dipole", p.dipole);
  t.add_numbers("chord_dipole", p.chord_dipole);
  t.add_numbers("local", p.local);
  t.add_numbers("exact_error", p.exact_error);
  t.add_texts("exact_status", std::move(status));
  for (const NamedColumn& c : renderer) t.add_numbers(c.name, c.values);
  return t;
}

}  // namespace

const std::vector<std::string>& lit_options() {
  static const std::vector<std::string> options = {
      "sigma-s", "sigma-a", "eta",       "radius", "angles",   "samples",
      "material", "channel", "backend", "precision", "device", "tolerance",
      "source",   "boundary", "models",    "pbd-depth", "g",      "diffusion", "exitance"};
  return options;
}

CommandTable lit_table(const std::vector<std::string>& args, const Arguments& a,
                       const TableContext& context) {
  ResolvedLit r = resolve(a);
  if (r.options.model.single_scattering)
    throw UsageError("--single-scattering: not computed under the distant light yet (issue "
                     "#21); it is a term of the pencil beam's profile (profile, mc --light pencil)");
  r.options.cancel = context.cancel;
  const auto summer = choose_summer("lit", r.backend, context);
  const LitProfile p =
      lit_profiles({r.medium.medium}, r.medium.radius_mm, r.angles, r.options, summer.get())
          .front();
  LitColumnOptions lo;
  lo.tolerance = std::max(r.options.tolerance, 1e-6);
  lo.pbd_depth = r.pbd_depth;
  const std::vector<NamedColumn> renderer =
      renderer_lit_columns(r.medium.medium, r.medium.radius_mm, r.angles, r.renderer, lo);
  CommandTable t = make_table(args, r, p, renderer);
  // What the scene needs (issue #24): how far from the light each simpler column follows exact.
  int k = 0;
  for (const auto& [name, column] : {std::pair<const char*, const std::vector<double>*>{"dipole", &p.dipole},
                                     {"chord_dipole", &p.chord_dipole}, {"local", &p.local}})
    t.add("needs " + std::to_string(k++),
          "against exact, " + agreement_text(name, p.angle_deg, *column, p.exact, p.exact_error, "gamma", " deg"));
  for (std::size_t i = 0; i < renderer.size(); ++i)
    t.add("needs " + std::to_string(k++),
          "against exact, " + agreement_text(renderer[i].name, p.angle_deg, renderer[i].values, p.exact,
                                             p.exact_error, "gamma", " deg"));
  t.fell_back = r.backend.backend == "opencl" && !summer;
  return t;
}

int run_lit(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return run_table_command("lit", kLitHelp, lit_options(), lit_table, args, {}, out, err);
}

}  // namespace sss::cli
