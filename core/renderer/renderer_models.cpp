#include "renderer/renderer_models.h"

#include <algorithm>
#include <cmath>

#include "geometry.h"
#include "lighting/distant_light.h"
#include "numerics/parallel_for.h"
#include "numerics/quadrature.h"
#include "parameter_error.h"
#include "renderer/directional_dipole.h"
#include "renderer/normalized_diffusion.h"
#include "renderer/photon_beam_diffusion.h"
#include "renderer/vec3.h"
#include "sphere_profile.h"

namespace sss {
namespace {

constexpr double kDegree = M_PI / 180;

struct ColumnInfo {
  RendererColumn column;
  RendererModel model;
  const char* name;
  const char* description;
};

const ColumnInfo kColumns[] = {
    {RendererColumn::pbd, RendererModel::pbd, "pbd",
     "photon beam diffusion [HCJ13] as pbrt-v4: multiple + single scattering, at the chord; "
     "oblique-incidence form under the distant light, its depth integral converged there "
     "(pbd_depth)"},
    {RendererColumn::pbd_multiple, RendererModel::pbd, "pbd_multiple",
     "photon beam diffusion, multiple scattering only"},
    {RendererColumn::burley, RendererModel::burley, "burley",
     "normalized diffusion [CB15], searchlight fit s = 1.85 - A + 7|A - 0.8|^3, l = 1/sigma_t', "
     "A = pbd's rho_eff, at the chord"},
    {RendererColumn::burley_diffuse, RendererModel::burley, "burley_diffuse",
     "normalized diffusion [CB15], diffuse-surface fit s = 1.9 - A + 3.5(A - 0.8)^2 (Cycles), "
     "l = 1/sigma_t'"},
    {RendererColumn::burley_dmfp, RendererModel::burley, "burley_dmfp",
     "normalized diffusion [CB15], searchlight fit in the diffuse mean free path, "
     "s = 3.5 + 100(A - 0.33)^4, l = 1/sigma_tr"},
    {RendererColumn::directional_dipole, RendererModel::directional_dipole,
     "directional-dipole",
     "directional dipole [FHK14] with the modified tangent plane: entry and exit points, "
     "normals and the refracted direction; flagged: its half-space total is 26-57 % above "
     "radiative transport at albedo 0.9-0.999 (README, 'Today's renderer models')"},
};

const ColumnInfo& info(RendererColumn c) {
  for (const ColumnInfo& i : kColumns)
    if (i.column == c) return i;
  return kColumns[0];
}

BurleyFit fit_of(RendererColumn c) {
  switch (c) {
    case RendererColumn::burley_diffuse: return BurleyFit::diffuse_surface_mfp;
    case RendererColumn::burley_dmfp: return BurleyFit::searchlight_dmfp;
    default: return BurleyFit::searchlight_mfp;
  }
}

// Normalized diffusion with σa = 0 has no diffuse mean free path (1/σtr = ∞): its dmfp
// profile is 0 everywhere.
double burley_at(const RendererMedium& m, RendererColumn c, double r_mm) {
  const BurleyFit fit = fit_of(c);
  if (fit == BurleyFit::searchlight_dmfp && !(m.quantities.sigma_tr_per_mm > 0)) return 0;
  return burley_profile(m.burley_albedo, burley_length_mm(m.medium, fit), fit, r_mm);
}

// A planar model of the distance only (the pencil's models but the directional dipole),
// as exitance per unit power entering.
double zonal_exitance(const RendererMedium& m, RendererColumn c, double r_mm) {
  switch (c) {
    case RendererColumn::pbd:
      return pbd_multiple_scattering(m.medium, r_mm) + pbd_single_scattering(m.medium, r_mm);
    case RendererColumn::pbd_multiple: return pbd_multiple_scattering(m.medium, r_mm);
    default: return burley_at(m, c, r_mm);
  }
}

// Entry x_i with normal n_i, refracted direction w into the medium, exit x_o with normal
// n_o: exitance per unit power entering. Photon beam diffusion in its oblique form, in the
// tangent frame of the entry with the exit at the chord distance along the tangential
// direction of x_o − x_i.
// Photon beam diffusion's two terms, integrated apart under the distant light so that `pbd`
// and `pbd_multiple` share the costly multiple-scattering integral.
enum class PbdPart { both, multiple, single };

double oriented_exitance(const RendererMedium& m, RendererColumn c, Vec3 x_i, Vec3 n_i, Vec3 w,
                         Vec3 x_o, Vec3 n_o, PbdPart part = PbdPart::both,
                         PbdDepthRule rule = PbdDepthRule::pbrt) {
  if (c == RendererColumn::directional_dipole)
    return directional_dipole(m.dirpole, x_i, n_i, w, x_o, n_o);
  if (c != RendererColumn::pbd && c != RendererColumn::pbd_multiple)
    return zonal_exitance(m, c, length(x_o - x_i));
  const Vec3 d = x_o - x_i;
  const double chord = length(d);
  Vec3 t = d - dot(d, n_i) * n_i;
  const double tl = length(t);
  // At x_o = x_i any tangent will do; the exit offset is then 0.
  if (!(tl > 1e-300)) t = std::fabs(n_i.x) < 0.9 ? cross(n_i, Vec3{1, 0, 0}) : cross(n_i, Vec3{0, 1, 0});
  t = normalized(t);
  const Vec3 b = cross(n_i, t);
  const Vec3 local_w{dot(w, t), dot(w, b), dot(w, n_i)};
  const Vec3 exit{chord, 0, 0};
  if (c == RendererColumn::pbd_multiple) part = PbdPart::multiple;
  const PbdParts e = pbd_oblique_parts(m.pbd, local_w, exit, rule, part != PbdPart::single,
                                       part != PbdPart::multiple);
  return e.multiple + e.single;
}

// Snell: the direction into the medium of light from the unit direction `to_light`, at a
// surface with outward normal n, μ = n·to_light > 0.
Vec3 refracted(Vec3 to_light, Vec3 n, double mu, double eta) {
  const double cos_t = std::sqrt(std::max(0.0, 1 - (1 - mu * mu) / (eta * eta)));
  return (-1.0 / eta) * (to_light - mu * n) - cos_t * n;
}

// ∫₀^φmax f(φ) dφ over a ring's lit arc, to max(rel_tol |value|, abs_tol). A whole ring
// (φmax = π) is half of a smooth periodic function, even about φ = 0: the trapezoidal rule
// converges geometrically there, and doubling its intervals (8, 16, …, 512) reuses every
// node, so |T_2N − T_N| (≈ T_N's error, far above T_2N's) is the stopping test. A clipped
// arc ends where μ_i = 0 (h ~ μ², not periodic): adaptive Gauss–Kronrod. The oblique kernels
// are sharply directional at the exit's scale (photon beam diffusion needs 16–64 intervals
// there at 1e-6; 16 fixed Gauss–Legendre nodes were 1e-5 off).
// `jump` in (0, φmax): the integrand jumps there; both sides by adaptive Gauss–Kronrod.
template <class F>
double arc_integral(const F& f, double phi_max, double rel_tol, double abs_tol,
                    double jump = -1) {
  if (jump > 0 && jump < phi_max)
    return adaptive_kronrod(f, {0.0, jump, phi_max}, rel_tol, abs_tol).value;
  if (phi_max < M_PI) return adaptive_kronrod(f, {0.0, phi_max}, rel_tol, abs_tol).value;
  constexpr std::size_t kFirst = 8, kMost = 512;
  double sum = 0.5 * (f(0.0) + f(M_PI));
  for (std::size_t k = 1; k < kFirst; ++k) sum += f(M_PI * k / kFirst);
  double value = sum * M_PI / kFirst;
  for (std::size_t n = kFirst; n < kMost; n *= 2) {
    for (std::size_t k = 1; k < 2 * n; k += 2) sum += f(M_PI * k / (2 * n));
    const double next = sum * M_PI / (2 * n);
    const bool done = std::fabs(next - value) <= std::max(rel_tol * std::fabs(next), abs_tol);
    value = next;
    if (done) break;
  }
  return value;
}

// The directional dipole changes its real source's distance where μ0 = −n_o·ω12 changes
// sign (directional_dipole.cpp: d_r² = r² + (1/(3σt'))² behind it), a jump on a ring
// wherever the kernel is not negligible there (R0 of a few transport lengths). With n_o = ẑ,
// x_i at angle θ from the exit and μ = n_i·L its incidence cosine,
//   μ0(μ) = (cos γ − μ cos θ)/η + cos θ cos θt(μ),  cos θt = sqrt(1 − (1 − μ²)/η²),
// whose derivative (cos θ/η)(μ/(η cos θt) − 1) has the sign of −cos θ: one root μ* at most,
// and squared, cos²θ (η² − 1) = cos²γ − 2 μ* cos θ cos γ. The azimuth of μ* on the ring
// (μ = cos θ cos γ + sin θ sin γ cos φ), or −1 when it has none.
double backlit_switch_phi(double theta, double gamma, double eta) {
  const double ct = std::cos(theta), st = std::sin(theta), cg = std::cos(gamma), sg = std::sin(gamma);
  if (!(std::fabs(ct * cg) > 1e-300) || !(st * sg > 0)) return -1;
  const double mu = (cg * cg - ct * ct * (eta * eta - 1)) / (2 * ct * cg);
  if (!(mu > 0 && mu <= 1)) return -1;
  const double cos_t = std::sqrt(std::max(0.0, 1 - (1 - mu * mu) / (eta * eta)));
  const double mu0 = (cg - mu * ct) / eta + ct * cos_t;
  if (!(std::fabs(mu0) <= 1e-9)) return -1;  // a root of the squared form only
  const double cos_phi = (mu - ct * cg) / (st * sg);
  if (!(cos_phi > -1 && cos_phi < 1)) return -1;
  return std::acos(cos_phi);
}

// B/E0 on the sphere at γ: R0² ∫∫ E h(μ_i) sin θ dθ dφ over the lit entry points, θ the
// angle between entry and exit and φ its azimuth about the exit (φ = 0 towards the light).
double sphere_lit(const RendererMedium& m, RendererColumn c, PbdPart part, PbdDepthRule rule,
                  double radius, double gamma, double rel_tol, double abs_tol) {
  const double eta = m.medium.eta;
  const Vec3 n_o{0, 0, 1}, x_o{0, 0, 0};  // the sphere's centre at (0, 0, −R0)
  const Vec3 to_light{std::sin(gamma), 0, std::cos(gamma)};
  auto ring = [&](double theta) {
    const double st = std::sin(theta), ct = std::cos(theta);
    const double sg = to_light.x, cg = to_light.z;
    // μ_i = cos θ cos γ + sin θ sin γ cos φ > 0 for cos φ > −cot θ cot γ.
    double phi_max = M_PI;
    if (st * sg > 0) {
      const double limit = -ct * cg / (st * sg);
      if (limit >= 1) return 0.0;
      if (limit > -1) phi_max = std::acos(limit);
    } else if (ct * cg <= 0) {
      return 0.0;
    }
    const double s2h = std::sin(0.5 * theta);
    auto at = [&](double phi) {
      const Vec3 n_i{st * std::cos(phi), st * std::sin(phi), ct};
      const double mu = dot(n_i, to_light);
      if (!(mu > 0)) return 0.0;
      const Vec3 x_i{radius * n_i.x, radius * n_i.y, -2 * radius * s2h * s2h};
      const Vec3 w = refracted(to_light, n_i, mu, eta);
      return entering_power_density(eta, mu) *
             oriented_exitance(m, c, x_i, n_i, w, x_o, n_o, part, rule);
    };
    // The ring's share of the tolerances: half of the relative one, and of the absolute
    // one per unit θ (ring(θ) = 2 R0² sin θ × the arc integral).
    const double scale = 2 * st * radius * radius;
    const double arc_abs = scale > 0 ? 0.5 * abs_tol / (M_PI * scale) : 0;
    const double jump = c == RendererColumn::directional_dipole
                            ? backlit_switch_phi(theta, gamma, eta) : -1;
    return scale * arc_integral(at, phi_max, 0.5 * rel_tol, arc_abs, jump);  // both sides of φ = 0
  };
  const double lo = std::max(0.0, gamma - M_PI / 2), hi = std::min(M_PI, gamma + M_PI / 2);
  if (!(hi > lo)) return 0;
  // Panels graded on the model's scale, one transport length over R0, and an edge where the
  // lit region's boundary first cuts the rings (θ = |π/2 − γ|).
  std::vector<double> edges{lo, hi};
  const double width = m.quantities.z0_mm / radius;
  for (double e = width / 16; e < M_PI; e *= 2) edges.push_back(lo + e);
  edges.push_back(std::fabs(M_PI / 2 - gamma));
  std::vector<double> inside;
  for (double e : edges)
    if (e >= lo && e <= hi) inside.push_back(e);
  std::sort(inside.begin(), inside.end());
  inside.erase(std::unique(inside.begin(), inside.end()), inside.end());
  return adaptive_kronrod(ring, inside, rel_tol, abs_tol).value;
}

// B/E0 on the half-space at γ: h(cos γ) ∫ E dA over the plane, x_i = x_o + ρ(cos φ, sin φ);
// ρ = ℓ u/(1 − u) maps [0, ∞) onto [0, 1).
double plane_total(const RendererMedium& m, RendererColumn c, PbdPart part, PbdDepthRule rule,
                   double gamma, double rel_tol) {
  const double eta = m.medium.eta, mu = std::cos(gamma);
  const Vec3 n{0, 0, 1}, x_o{0, 0, 0};
  const Vec3 to_light{std::sin(gamma), 0, mu};
  const Vec3 w = refracted(to_light, n, mu, eta);
  const double ell = m.quantities.z0_mm;
  auto radial = [&](double u) {
    if (!(u < 1)) return 0.0;
    const double rho = ell * u / (1 - u), jac = ell / ((1 - u) * (1 - u));
    auto at = [&](double phi) {  // φ in [0, π], mirror-symmetric
      const Vec3 x_i{rho * std::cos(phi), rho * std::sin(phi), 0};
      return oriented_exitance(m, c, x_i, n, w, x_o, n, part, rule);
    };
    return 2 * arc_integral(at, M_PI, 0.25 * rel_tol, 0) * rho * jac;
  };
  std::vector<double> edges{0, 1};
  for (double e = 1.0 / 64; e < 1; e *= 2) edges.push_back(e / (1 + e));
  for (double e = 1; e < 1e6; e *= 4) edges.push_back(e / (1 + e));
  std::sort(edges.begin(), edges.end());
  return adaptive_kronrod(radial, edges, rel_tol).value;
}

bool oriented(RendererColumn c) {
  return c == RendererColumn::directional_dipole || c == RendererColumn::pbd ||
         c == RendererColumn::pbd_multiple;
}

void validate_distances(const Medium& medium, double radius_mm, const std::vector<double>& s) {
  validate_radius(medium, radius_mm);
  const double limit = max_distance_mm(radius_mm);
  for (double d : s) require_in_range("distance", d, 0.0, limit, "mm");
}

}  // namespace

const std::vector<RendererModel>& all_renderer_models() {
  static const std::vector<RendererModel> all{RendererModel::pbd, RendererModel::burley,
                                              RendererModel::directional_dipole};
  return all;
}

const char* renderer_model_name(RendererModel m) {
  switch (m) {
    case RendererModel::pbd: return "pbd";
    case RendererModel::burley: return "burley";
    case RendererModel::directional_dipole: return "directional-dipole";
  }
  return "?";
}

std::optional<RendererModel> renderer_model_from_name(const std::string& name) {
  for (RendererModel m : all_renderer_models())
    if (name == renderer_model_name(m)) return m;
  return std::nullopt;
}

const std::vector<RendererColumn>& renderer_columns(RendererModel m) {
  static const std::vector<RendererColumn> pbd{RendererColumn::pbd, RendererColumn::pbd_multiple};
  static const std::vector<RendererColumn> burley{
      RendererColumn::burley, RendererColumn::burley_diffuse, RendererColumn::burley_dmfp};
  static const std::vector<RendererColumn> dd{RendererColumn::directional_dipole};
  switch (m) {
    case RendererModel::pbd: return pbd;
    case RendererModel::burley: return burley;
    case RendererModel::directional_dipole: return dd;
  }
  return dd;
}

const char* renderer_column_name(RendererColumn c) { return info(c).name; }
std::string renderer_column_description(RendererColumn c) { return info(c).description; }
RendererModel model_of(RendererColumn c) { return info(c).model; }

std::vector<RendererColumn> renderer_columns(const std::vector<RendererModel>& models) {
  std::vector<RendererColumn> out;
  std::vector<RendererModel> seen;
  for (RendererModel m : models) {
    if (std::find(seen.begin(), seen.end(), m) != seen.end()) continue;
    seen.push_back(m);
    for (RendererColumn c : renderer_columns(m)) out.push_back(c);
  }
  return out;
}

RendererMedium renderer_medium(const Medium& medium, bool with_burley_albedo) {
  RendererMedium m;
  m.medium = medium;
  m.quantities = derive(medium);
  m.burley_albedo = with_burley_albedo ? pbd_total_reflectance(medium) : NAN;
  m.pbd = pbd_constants(medium);
  m.dirpole = directional_dipole_constants(medium);
  return m;
}

bool uses_burley_albedo(const std::vector<RendererColumn>& columns) {
  for (RendererColumn c : columns)
    if (c == RendererColumn::burley || c == RendererColumn::burley_diffuse ||
        c == RendererColumn::burley_dmfp)
      return true;
  return false;
}

double renderer_pencil(const RendererMedium& m, RendererColumn c, double radius_mm,
                       double distance_mm) {
  const double alpha = m.quantities.albedo;
  // Normal incidence: photon beam diffusion is pbrt's normal form, of the distance only.
  const bool directional = c == RendererColumn::directional_dipole;
  if (std::isinf(radius_mm)) {
    if (!directional) return zonal_exitance(m, c, distance_mm) / alpha;
    const Vec3 n{0, 0, 1};
    return oriented_exitance(m, c, {0, 0, 0}, n, {0, 0, -1}, {distance_mm, 0, 0}, n) / alpha;
  }
  const SurfacePoint p = surface_point(distance_mm, radius_mm);
  if (!directional) return zonal_exitance(m, c, chord_mm(p, radius_mm)) / alpha;
  // The entry at the origin, the centre at (0, 0, −R0): x_o − x_i without cancellation.
  const double st = std::sin(p.theta);
  const Vec3 n_o{st, 0, std::cos(p.theta)};
  const Vec3 x_o{radius_mm * st, 0, -2 * radius_mm * p.sin2_half};
  return oriented_exitance(m, c, {0, 0, 0}, {0, 0, 1}, {0, 0, -1}, x_o, n_o) / alpha;
}

std::vector<NamedColumn> renderer_pencil_columns(const Medium& medium, double radius_mm,
                                                 const std::vector<double>& distances_mm,
                                                 const std::vector<RendererColumn>& columns) {
  validate_distances(medium, radius_mm, distances_mm);
  std::vector<NamedColumn> out;
  if (columns.empty()) return out;
  const RendererMedium m = renderer_medium(medium, uses_burley_albedo(columns));
  for (RendererColumn c : columns) {
    NamedColumn col{c, renderer_column_name(c), std::vector<double>(distances_mm.size())};
    for (std::size_t i = 0; i < distances_mm.size(); ++i)
      col.values[i] = renderer_pencil(m, c, radius_mm, distances_mm[i]);
    out.push_back(std::move(col));
  }
  return out;
}

std::vector<NamedColumn> renderer_lit_columns(const Medium& medium, double radius_mm,
                                              const std::vector<double>& angles_deg,
                                              const std::vector<RendererColumn>& columns,
                                              const LitColumnOptions& options) {
  validate_radius(medium, radius_mm);
  require_in_range("tolerance", options.tolerance, 1e-12, 1e-3, "");
  for (double a : angles_deg) require_in_range("angle", a, 0.0, 180.0, "deg");
  std::vector<NamedColumn> out;
  if (columns.empty()) return out;
  const RendererMedium m = renderer_medium(medium);
  const double eta = medium.eta;
  // Values above 1e-3 of the flat surface's peak meet `tolerance` relatively.
  const double abs_tol =
      options.tolerance * 1e-3 * entering_power_density(eta, 1.0) * m.burley_albedo;
  // One integral per angle of one kernel (a column, or one of photon beam diffusion's terms).
  const PbdDepthRule rule = options.pbd_depth;
  auto integrate = [&](RendererColumn c, PbdPart part) {
    std::vector<double> values(angles_deg.size());
    if (std::isinf(radius_mm)) {
      // The flat surface: one total per incidence; the zonal models' is the same for all.
      const double zonal_total = oriented(c) ? 0 : plane_total(m, c, part, rule, 0, options.tolerance);
      parallel_for(angles_deg.size(), [&](std::size_t i) {
        const double gamma = angles_deg[i] * kDegree;
        const double h = entering_power_density(eta, std::sin(M_PI / 2 - gamma));
        values[i] = h > 0 ? h * (oriented(c) ? plane_total(m, c, part, rule, gamma, options.tolerance)
                                             : zonal_total)
                          : 0.0;
      }, options.cancel);
    } else {
      parallel_for(angles_deg.size(), [&](std::size_t i) {
        values[i] = sphere_lit(m, c, part, rule, radius_mm, angles_deg[i] * kDegree,
                               0.5 * options.tolerance, abs_tol);
      }, options.cancel);
    }
    return values;
  };
  std::vector<double> multiple, single;  // photon beam diffusion's, once computed
  for (RendererColumn c : columns) {
    NamedColumn col{c, renderer_column_name(c), {}};
    if (c == RendererColumn::pbd || c == RendererColumn::pbd_multiple) {
      if (multiple.empty()) multiple = integrate(RendererColumn::pbd, PbdPart::multiple);
      col.values = multiple;
      if (c == RendererColumn::pbd) {
        if (single.empty()) single = integrate(RendererColumn::pbd, PbdPart::single);
        for (std::size_t i = 0; i < single.size(); ++i) col.values[i] += single[i];
      }
    } else {
      col.values = integrate(c, PbdPart::both);
    }
    out.push_back(std::move(col));
  }
  return out;
}

}  // namespace sss
