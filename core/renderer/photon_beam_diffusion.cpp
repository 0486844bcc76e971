#include "renderer/photon_beam_diffusion.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "numerics/quadrature.h"
#include "parameter_error.h"

// Photon beam diffusion [HCJ13] as pbrt-v4 evaluates it: mmp/pbrt-v4 src/pbrt/bssrdf.cpp,
// BeamDiffusionMS (multiple scattering) and BeamDiffusionSS (single scattering), with
// FresnelMoment1/2 (src/pbrt/util/scattering.cpp) and FrDielectric, HenyeyGreenstein
// (src/pbrt/util/scattering.h). The derivation is in PBR 3rd ed. §15.5 (equation numbers
// below are the book's, as pbrt-v3's src/core/bssrdf.cpp comments cite them; we found no
// copy of the paper to give its own). [HCJ13]'s companion technical report (Habel,
// Christensen, Jarosz, "Classical and improved diffusion theory for subsurface
// scattering", 2013) sets out the same Grosjean source, boundary condition and exitance.
//
// Normalisation and the albedo factors
// ------------------------------------
// Both parts are exitance per unit area (mm^-2) per unit power ENTERING the medium, i.e.
// after the entry's Fresnel (not included) and after the exit's (included), for a pencil
// beam of unit power refracted into the half-space:
// - The beam's first scatterings form a line source of density σs' e^{−σt' t} per unit
//   length t along the refracted ray (per unit entering power). The depth quadrature
//   draws t from the pdf σt' e^{−σt' t}, so each sample carries σs'/σt': the FIRST ρ'.
// - Each scattering point is a unit isotropic point source in Grosjean's modified
//   monopole (PBR §15.5.4, D_G in eq. 15.24): φ_G = e^{−σt' r}/(4π r²) + ρ' φ_M(r; D_G).
//   Its uncollided part is what single scattering carries; the diffusive part is scaled
//   by ρ', the chance that the light emitted there scatters again rather than being
//   absorbed at its next collision: the SECOND ρ'. Hence pbrt's kappa·rhop·rhop·E.
// - The exitance E = cPhi φ_D + cE n·E_D (PBR eqs. 15.31–15.32) integrates the diffusion
//   radiance against (1 − Fr) cos θ over the outgoing hemisphere, so it is already after
//   the exit's Fresnel; single scattering carries (1 − FrDielectric) |cos θo| explicitly.
// So MS is light scattered at least twice, SS light scattered exactly once, both per unit
// power entering. The program's columns are exitance per unit total source strength α'
// (the exact sphere model's reflectance is per unit source power, and that times α' is
// exitance per unit power entering, PHYSICS.md §1): a column is (MS + SS)/α'.
//
// Numerics that differ from pbrt's float code only in rounding: the fluence difference
// e^{−σtr dr}/dr − e^{−σtr dv}/dv is formed without cancellation (dv − dr from
// dv² − dr² = 4h(z + h)), so that the far tail keeps its digits; κ uses expm1.
//
// The oblique form (no pbrt counterpart)
// --------------------------------------
// [HCJ13] integrate dipoles along the refracted beam for any incidence; the paper's text
// was not available to us, so what follows is the natural generalisation of pbrt's
// formulas, written down here exactly:
// - real source at x_r = t ω (entry at the origin, ω = refracted, ω.z < 0): depth
//   z = −t ω.z, lateral offset from the exit ρ = exit_xy − t ω_xy, dr = |exit − x_r|;
// - its image mirrored in the extrapolated plane z = h above the surface (h = −ze):
//   x_v = (t ω_x, t ω_y, 2h − t ω_z), dv = |exit − x_v| = sqrt(ρ² + (z + 2h)²);
// - the exitance is the normal-incidence dipole formula with these 3-D distances and the
//   real source's depth z (n·E of each pole is its height difference over d³);
// - κ = 1 − e^{−2σt'(dr + t)} with t the path length along the beam (= z at normal
//   incidence, where pbrt writes zr). This is also what a public OptiX implementation of
//   PBD with oblique incidence does (kappa = 1 − exp(−2σt(d_r + t)), z_r = t cos θt,
//   d_v² = d_r² + 2 z_r d_e + d_e²), found in the code index without its repository name;
// - the depth samples are pbrt's, in t: t_i = −ln(1 − (i + ½)/n)/σt', weight ρ'/n each.
// Single scattering along the oblique ray: scatter point t ω, segment to the exit of
// length d, cos θo = z/d, attenuation e^{−σt(t + d)}, phase 1/(4π) (g = 0), exit Fresnel
// (1 − FrDielectric(−cos θo, η)) |cos θo| / d². Total internal reflection removes the
// scatter points from which the exit lies outside the escape cone; they form t < t1, t1
// the positive root of (t ω.z)² = (η² − 1)|exit_xy − t ω_xy|² (the quadratic below; at
// normal incidence t1 = r sqrt(η² − 1), pbrt's tCrit), and pbrt's sampling starts there:
// t_i = t1 − ln(1 − (i + ½)/n)/σt, weight ρ e^{−σt t1}/n.
// Both reduce to the normal-incidence expressions, term by term, for ω = (0, 0, −1).

namespace sss {
namespace {

constexpr double kInv4Pi = 0.07957747154594766788;
constexpr double kPi = 3.14159265358979323846;

}  // namespace

PbdConstants pbd_constants(const Medium& m) {
  validate(m);
  PbdConstants c;
  const double sigma_s = m.sigma_s_per_mm, sigma_a = m.sigma_a_per_mm;
  c.sigma_t = sigma_a + sigma_s;
  c.rho = sigma_s / c.sigma_t;
  c.d_g = (2 * sigma_a + sigma_s) / (3 * c.sigma_t * c.sigma_t);
  c.sigma_tr = std::sqrt(sigma_a / c.d_g);
  const double fm1 = pbrt::fresnel_moment1(m.eta), fm2 = pbrt::fresnel_moment2(m.eta);
  c.h = 2 * c.d_g * (1 + 3 * fm2) / (1 - 2 * fm1);
  c.c_phi = 0.25 * (1 - 2 * fm1);
  c.c_e = 0.5 * (1 - 3 * fm2);
  c.eta = m.eta;
  return c;
}

namespace {

void require_samples(int depth_samples) {
  if (depth_samples >= 1) return;
  throw ParameterError("depth_samples", depth_samples, "[1, 2147483647]", "");
}

void require_distance(double r_mm) {
  if (r_mm >= 0 && std::isfinite(r_mm)) return;  // false for NaN
  throw ParameterError("distance", r_mm, "[0, inf) mm, finite", "mm");
}

void require_geometry(const Medium& m, Vec3 w, Vec3 exit) {
  const double len = length(w);
  const double sin2 = w.x * w.x + w.y * w.y;
  // A refracted direction lies in the cone sin θ ≤ 1/η (Snell from outside); a few
  // roundings of slack at its rim.
  if (!(std::fabs(len - 1) <= 1e-9) || !(w.z < 0) ||
      !(sin2 * m.eta * m.eta <= 1 + 1e-12)) {
    const double value = !(std::fabs(len - 1) <= 1e-9) ? len : !(w.z < 0) ? w.z : sin2;
    throw ParameterError("refracted", value,
                         "a unit vector (|length - 1| <= 1e-9) into the medium (z < 0) "
                         "within the refraction cone (x^2 + y^2 <= 1/eta^2); the value "
                         "shown is the first violated: length, z or x^2 + y^2",
                         "");
  }
  if (!std::isfinite(exit.x) || !std::isfinite(exit.y) || !std::isfinite(exit.z) ||
      !(std::fabs(exit.z) <= 1e-12 * (1 + std::fabs(exit.x) + std::fabs(exit.y)))) {
    const double value =
        std::isfinite(exit.x) ? (std::isfinite(exit.y) ? exit.z : exit.y) : exit.x;
    throw ParameterError("exit", value,
                         "finite, on the surface: |z| <= 1e-12 (1 + |x| + |y|) mm", "mm");
  }
}

// σt'·t_i of pbrt's depth samples, SampleExponential((i + ½)/n, 1) = −ln(1 − (i + ½)/n);
// kept once for n = 100 (pbrt's), computed on the fly otherwise.
double unit_depth(int i, int n) {
  static const std::array<double, kPbrtDepthSamples> table = [] {
    std::array<double, kPbrtDepthSamples> t{};
    for (int k = 0; k < kPbrtDepthSamples; ++k)
      t[k] = -std::log1p(-(k + 0.5) / kPbrtDepthSamples);
    return t;
  }();
  if (n == kPbrtDepthSamples) return table[i];
  return -std::log1p(-(i + 0.5) / n);
}

// κ·E of one real point source of unit power at depth z (mm) below the surface and its
// negative image at height z + 2h above the surface (mirrored in the extrapolated plane
// at height h), seen from a surface point at squared lateral distance rho_sq from both; t
// is the source's path length along the beam (for κ). BeamDiffusionMS's loop body, less
// the ρ'².
double dipole_exitance(const PbdConstants& c, double rho_sq, double z, double t) {
  const double zv = z + 2 * c.h;  // the image's height above the surface (pbrt: −zv)
  const double dr = std::sqrt(rho_sq + z * z), dv = std::sqrt(rho_sq + zv * zv);
  // φ_D = (1/(4π D_G)) (e^{−σtr dr}/dr − e^{−σtr dv}/dv), PBR eq. 15.27. With
  // Δ = dv − dr = (dv² − dr²)/(dr + dv) = 4h(z + h)/(dr + dv) (both poles share rho_sq):
  // e^{−σtr dr}/dr − e^{−σtr dv}/dv = e^{−σtr dr} (Δ − dr·expm1(−σtr Δ))/(dr dv), a sum
  // of two non-negative terms; e^{−σtr dv} = e^{−σtr dr} (1 + expm1(−σtr Δ)).
  const double delta = 4 * c.h * (z + c.h) / (dr + dv);
  const double em1 = std::expm1(-c.sigma_tr * delta);
  const double er = std::exp(-c.sigma_tr * dr), ev = er + er * em1;
  const double phi = kInv4Pi / c.d_g * er * (delta - dr * em1) / (dr * dv);
  // n·E_D, the outward normal component of the vector irradiance (pbrt's EDn, its
  // "−n·E" with n pointing into the medium), PBR eq. 15.27: the real pole's height
  // difference to the exit is z, the (negative) image's is −zv.
  const double edn = kInv4Pi * (z * (1 + c.sigma_tr * dr) * er / (dr * dr * dr) +
                                zv * (1 + c.sigma_tr * dv) * ev / (dv * dv * dv));
  const double kappa = -std::expm1(-2 * c.sigma_t * (dr + t));  // [HCJ13]'s κ
  return kappa * (c.c_phi * phi + c.c_e * edn);
}

// BeamDiffusionSS's loop body for a scatter point whose segment to the exit has length d
// and cosine cos_o = z/d with the normal, without the sample weight: e^{−σt d}/d² ·
// p · (1 − Fr(−cos θo, η)) |cos θo|, p = HenyeyGreenstein(cos θo, g = 0) = 1/(4π).
double single_exitance(const PbdConstants& c, double d, double cos_o) {
  return std::exp(-c.sigma_t * d) / (d * d) * kInv4Pi *
         (1 - pbrt::fr_dielectric(-cos_o, c.eta)) * std::fabs(cos_o);
}

double ms_normal(const PbdConstants& c, double r, int n) {
  double sum = 0;
  const double r_sq = r * r;
  for (int i = 0; i < n; ++i) {
    const double t = unit_depth(i, n) / c.sigma_t;  // pbrt's zr
    sum += dipole_exitance(c, r_sq, t, t);
  }
  return c.rho * c.rho * sum / n;
}

double ss_normal(const PbdConstants& c, double r, int n) {
  const double t_crit = r * std::sqrt(c.eta * c.eta - 1);
  double sum = 0;
  for (int i = 0; i < n; ++i) {
    const double t = t_crit + unit_depth(i, n) / c.sigma_t;
    const double d = std::sqrt(r * r + t * t);
    sum += single_exitance(c, d, t / d);
  }
  return c.rho * std::exp(-c.sigma_t * t_crit) * sum / n;
}

// The depth along the beam beyond which the exit lies inside the escape cone of the
// scatter point: the non-negative root t1 of a t² + 2 b t − k|ρ|² = 0, where
// a = ω.z² − k|ω_xy|², b = k (ρ·ω_xy), k = η² − 1 (a ≥ 0 for a refracted direction).
// Infinite when no point on the beam sees the exit inside its cone.
double escape_start(double eta, Vec3 w, double ex, double ey) {
  const double k = eta * eta - 1;
  const double c0 = k * (ex * ex + ey * ey);
  if (c0 == 0) return 0;
  const double a = std::fmax(0.0, w.z * w.z - k * (w.x * w.x + w.y * w.y));
  const double b = k * (ex * w.x + ey * w.y);
  const double s = std::sqrt(b * b + a * c0);
  if (b > 0) return c0 / (b + s);  // the two forms of the root, each without cancellation
  if (a > 0) return (s - b) / a;
  return INFINITY;
}

// The converged depth rule: ∫₀^∞ e^{−τ} g(τ) dτ, τ = σt'(t − t_start). Near τ = 0 the
// integrand varies on the scale `p` (σt' times the distance from the entry to the exit:
// the nearest source-to-exit distance is ≥ r sqrt(1 − 1/η²) at t ≈ r), beyond on the
// scale of e^{−τ}. So 8-point Gauss–Legendre on [0, p], [p, 2p], [2p, 4p], … (from
// [0, 1] when p ≥ 1) up to τ_end = 2 min(max(p, 1), 8), then 16-point Gauss–Laguerre on
// [τ_end, ∞), where g is smooth and decays (scaled to its decay, laguerre_from); far exits
// (p ≥ kFarDepth) without a close pass by one rule each (below). `sqrt_onset`: g starts
// like sqrt(τ) (single scattering's exit Fresnel at the critical angle, t = t1), so the
// first panel is integrated in y with τ = b y², which makes it smooth.
constexpr std::size_t kDepthPanelNodes = 8, kDepthTailNodes = 16, kDepthFarNodes = 24;
constexpr double kFarDepth = 6;
constexpr std::size_t kSingleFarNodes = 24;

// PbdDepthRule::reference: the same integral adaptively, in y = sqrt(τ) (smooth at a
// sqrt onset, harmless elsewhere) on panels graded geometrically from 1e-12, to 1e-13
// relative; y ≤ 7 leaves e^{−49} of the weight out.
template <class G>
double depth_integral_reference(const G& g) {
  std::vector<double> edges{0};
  for (double y = 1e-12; y < 7; y *= 2) edges.push_back(y);
  edges.push_back(7);
  const auto f = [&](double y) { return 2 * y * std::exp(-y * y) * g(y * y); };
  return adaptive_kronrod(f, edges, 1e-13, 0, 100000).value;
}

// Where the beam passes the exit closest (τ_near, at distance σt'·d_near = q) and q is
// small against τ_near (grazing beams, η near 1), the integrand peaks there on the scale q:
// panels graded geometrically from q on both sides of it.
struct NearPass {
  double tau = 0, q = 0;
};

// ∫_a^∞ e^{−τ} g(τ) dτ by n-point Gauss–Laguerre in x = s (τ − a), s = 1 + λ: where g falls
// like e^{−λτ} (the dipoles far along the beam: e^{−σtr t}, λ = σtr/σt') the rule then
// sees e^{−x} times a slowly varying function.
template <class G>
double laguerre_from(const G& g, double a, double lambda, const QuadratureRule& rule) {
  const double s = 1 + lambda, shift = 1 - 1 / s;
  double sum = 0;
  for (std::size_t k = 0; k < rule.node.size(); ++k) {
    const double x = rule.node[k];
    sum += rule.weight[k] * std::exp(x * shift) * g(a + x / s);
  }
  return std::exp(-a) * sum / s;
}

template <class G>
double depth_integral(const G& g, double p, bool sqrt_onset, NearPass near, double lambda,
                      PbdDepthRule rule) {
  if (rule == PbdDepthRule::reference) return depth_integral_reference(g);
  static const QuadratureRule& gl = gauss_legendre(kDepthPanelNodes);
  static const QuadratureRule& lag = gauss_laguerre(kDepthTailNodes);
  static const QuadratureRule& far = gauss_laguerre(kDepthFarNodes);
  static const QuadratureRule& onset = gauss_legendre(kSingleFarNodes);
  const bool close_pass = near.tau > 2 * near.q;
  if (p >= kFarDepth && !close_pass) {
    // A far exit without a close pass: g varies on scales ≥ 0.6 p, slower than e^{−τ}.
    // Multiple scattering: Gauss–Laguerre alone, scaled to g's decay (measured ≤ 1.2e-8
    // relative from p = 6 on; 20 points from p = 3 were 1.8e-6 off, so not there).
    if (!sqrt_onset) return laguerre_from(g, 0, lambda, far);
    // Single scattering: its sqrt onset spreads over τ ~ p while the integrand is gone by
    // τ ~ 25 (e^{−2τ}); in y = sqrt(τ), e^{−y²} 2y g(y²) is smooth, and Gauss–Legendre on
    // y ∈ [0, 5.5] integrates it.
    constexpr double kTop = 5.5;
    double sum = 0;
    for (std::size_t k = 0; k < kSingleFarNodes; ++k) {
      const double y = 0.5 * kTop * (1 + onset.node[k]);
      sum += onset.weight[k] * 0.5 * kTop * 2 * y * std::exp(-y * y) * g(y * y);
    }
    return sum;
  }
  // The panels' end: past the near-exit structure (τ ≈ p) and a mean free path on.
  const double end = std::fmax(2.0, std::fmin(2 * p, 16.0));
  double first = std::fmin(p, 1.0);
  if (!(first >= 0x1p-40)) first = 0x1p-40;  // below, the 1/τ adds only ln(p)-like terms
  double edges[96];
  std::size_t n = 0;
  edges[n++] = 0;
  for (double b = first; b < end; b *= 2) edges[n++] = b;
  edges[n++] = end;
  if (close_pass && near.tau < end) {
    for (double d = near.q; d < near.tau && n + 2 < 96; d *= 2) {
      edges[n++] = near.tau - d;
      if (near.tau + d < end) edges[n++] = near.tau + d;
    }
    edges[n++] = near.tau;
    std::sort(edges, edges + n);
  }
  double sum = 0;
  for (std::size_t i = 0; i + 1 < n; ++i) {
    const double a = edges[i], b = edges[i + 1];
    if (!(b > a)) continue;
    const double half = 0.5 * (b - a), mid = 0.5 * (a + b);
    double panel = 0;
    for (std::size_t k = 0; k < kDepthPanelNodes; ++k) {
      if (i == 0 && sqrt_onset) {
        const double y = 0.5 * (1 + gl.node[k]);  // τ = b y², dτ = 2 b y dy
        const double tau = b * y * y;
        panel += gl.weight[k] * b * y * std::exp(-tau) * g(tau);
      } else {
        const double tau = mid + half * gl.node[k];
        panel += gl.weight[k] * half * std::exp(-tau) * g(tau);
      }
    }
    sum += panel;
  }
  return sum + laguerre_from(g, end, lambda, lag);
}

// The beam t ω (from t_start on, in τ) passes the exit closest at t = exit·ω.
NearPass near_pass(const PbdConstants& c, Vec3 w, Vec3 exit, double t_start) {
  const double along = exit.x * w.x + exit.y * w.y;
  const double r_sq = exit.x * exit.x + exit.y * exit.y;
  return {c.sigma_t * (along - t_start), c.sigma_t * std::sqrt(std::fmax(0.0, r_sq - along * along))};
}

// The oblique form's integrands at path length t along the beam t ω: the dipole of the
// source there (multiple scattering, without ρ'²) and the once-scattered light from there
// (single scattering, without ρ and the sample weight).
double multiple_at(const PbdConstants& c, Vec3 w, Vec3 exit, double t) {
  const double px = exit.x - t * w.x, py = exit.y - t * w.y;
  return dipole_exitance(c, px * px + py * py, -t * w.z, t);
}

double single_at(const PbdConstants& c, Vec3 w, Vec3 exit, double t) {
  const double px = exit.x - t * w.x, py = exit.y - t * w.y;
  const double z = -t * w.z;
  const double d = std::sqrt(px * px + py * py + z * z);
  return single_exitance(c, d, z / d);
}

double ms_converged(const PbdConstants& c, Vec3 w, Vec3 exit, PbdDepthRule rule) {
  const double r = std::hypot(exit.x, exit.y);
  const auto g = [&](double tau) { return multiple_at(c, w, exit, tau / c.sigma_t); };
  return c.rho * c.rho * depth_integral(g, c.sigma_t * r, false, near_pass(c, w, exit, 0),
                                             c.sigma_tr / c.sigma_t, rule);
}

double ss_converged(const PbdConstants& c, Vec3 w, Vec3 exit, PbdDepthRule rule) {
  const double t1 = escape_start(c.eta, w, exit.x, exit.y);
  if (std::isinf(t1)) return 0;
  const double r = std::hypot(exit.x, exit.y);
  const auto g = [&](double tau) { return single_at(c, w, exit, t1 + tau / c.sigma_t); };
  return c.rho * std::exp(-c.sigma_t * t1) *
         depth_integral(g, c.sigma_t * std::fmax(r, t1), true, near_pass(c, w, exit, t1), 1,
                        rule);
}

double ms_pbrt(const PbdConstants& c, Vec3 w, Vec3 exit, int n) {
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += multiple_at(c, w, exit, unit_depth(i, n) / c.sigma_t);
  return c.rho * c.rho * sum / n;
}

double ss_pbrt(const PbdConstants& c, Vec3 w, Vec3 exit, int n) {
  const double t1 = escape_start(c.eta, w, exit.x, exit.y);
  if (std::isinf(t1)) return 0;
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += single_at(c, w, exit, t1 + unit_depth(i, n) / c.sigma_t);
  return c.rho * std::exp(-c.sigma_t * t1) * sum / n;
}

}  // namespace

namespace pbrt {

// The fits are summed in long double: FresnelMoment2's terms reach ~500 for a value ~0.1,
// which in double would cost ~1e4 ε of rounding (pbrt sums them in float).
double fresnel_moment1(double eta_d) {
  const long double eta = eta_d, eta2 = eta * eta, eta3 = eta2 * eta, eta4 = eta3 * eta,
                    eta5 = eta4 * eta;
  if (eta < 1)
    return static_cast<double>(0.45966L - 1.73965L * eta + 3.37668L * eta2 -
                               3.904945L * eta3 + 2.49277L * eta4 - 0.68441L * eta5);
  return static_cast<double>(-4.61686L + 11.1136L * eta - 10.4646L * eta2 +
                             5.11455L * eta3 - 1.27198L * eta4 + 0.12746L * eta5);
}

double fresnel_moment2(double eta_d) {
  const long double eta = eta_d, eta2 = eta * eta, eta3 = eta2 * eta, eta4 = eta3 * eta,
                    eta5 = eta4 * eta;
  if (eta < 1)
    return static_cast<double>(0.27614L - 0.87350L * eta + 1.12077L * eta2 -
                               0.65095L * eta3 + 0.07883L * eta4 + 0.04860L * eta5);
  const long double r_eta = 1 / eta, r_eta2 = r_eta * r_eta, r_eta3 = r_eta2 * r_eta;
  return static_cast<double>(-547.033L + 45.3087L * r_eta3 - 218.725L * r_eta2 +
                             458.843L * r_eta + 404.557L * eta - 189.519L * eta2 +
                             54.9327L * eta3 - 9.00603L * eta4 + 0.63942L * eta5);
}

double fr_dielectric(double cos_theta_i, double eta) {
  cos_theta_i = std::fmin(1.0, std::fmax(-1.0, cos_theta_i));
  if (cos_theta_i < 0) {  // arriving from the far side: swap the indices
    eta = 1 / eta;
    cos_theta_i = -cos_theta_i;
  }
  const double sin_i = std::sqrt(std::fmax(0.0, 1 - cos_theta_i * cos_theta_i));
  const double sin_t = sin_i / eta;
  if (sin_t >= 1) return 1;  // total internal reflection
  const double cos_t = std::sqrt(std::fmax(0.0, 1 - sin_t * sin_t));
  const double r_parl = (eta * cos_theta_i - cos_t) / (eta * cos_theta_i + cos_t);
  const double r_perp = (cos_theta_i - eta * cos_t) / (cos_theta_i + eta * cos_t);
  return (r_parl * r_parl + r_perp * r_perp) / 2;
}

}  // namespace pbrt

double pbd_multiple_scattering(const Medium& medium, double r_mm, int depth_samples) {
  const PbdConstants c = pbd_constants(medium);
  require_distance(r_mm);
  require_samples(depth_samples);
  return ms_normal(c, r_mm, depth_samples);
}

double pbd_single_scattering(const Medium& medium, double r_mm, int depth_samples) {
  const PbdConstants c = pbd_constants(medium);
  require_distance(r_mm);
  require_samples(depth_samples);
  return ss_normal(c, r_mm, depth_samples);
}

double pbd_oblique_multiple_scattering(const Medium& medium, Vec3 refracted, Vec3 exit,
                                       int depth_samples) {
  const PbdConstants c = pbd_constants(medium);
  require_geometry(medium, refracted, exit);
  require_samples(depth_samples);
  return ms_pbrt(c, refracted, exit, depth_samples);
}

double pbd_oblique_single_scattering(const Medium& medium, Vec3 refracted, Vec3 exit,
                                     int depth_samples) {
  const PbdConstants c = pbd_constants(medium);
  require_geometry(medium, refracted, exit);
  require_samples(depth_samples);
  return ss_pbrt(c, refracted, exit, depth_samples);
}

PbdParts pbd_oblique_parts(const PbdConstants& c, Vec3 refracted, Vec3 exit, PbdDepthRule rule,
                           bool with_multiple, bool with_single) {
  PbdParts out;
  const bool pbrt_rule = rule == PbdDepthRule::pbrt;
  if (with_multiple)
    out.multiple = pbrt_rule ? ms_pbrt(c, refracted, exit, kPbrtDepthSamples)
                             : ms_converged(c, refracted, exit, rule);
  if (with_single)
    out.single = pbrt_rule ? ss_pbrt(c, refracted, exit, kPbrtDepthSamples)
                           : ss_converged(c, refracted, exit, rule);
  return out;
}

namespace {

// ∫₀^∞ f(r) 2πr dr by adaptive Gauss–Kronrod over panels graded geometrically (ratio 4)
// from 1e-4/σt' (below the smallest depth sample's scale, 0.005/σt') out to where the
// profile is negligible: e^{−σtr r} below e^{−50}, or, at σa = 0, where the r^{-3} tail
// beyond leaves less than 1e-14 of the total (capped at 1e14/σt').
template <class F>
double radial_total(const PbdConstants& c, const F& profile) {
  const double scale = 1 / c.sigma_t;
  double r_max = 1e14 * scale;
  if (c.sigma_tr > 0) r_max = std::fmin(r_max, 50 / c.sigma_tr + 50 * scale);
  std::vector<double> edges{0};
  for (double r = 1e-4 * scale; r < r_max; r *= 4) edges.push_back(r);
  edges.push_back(r_max);
  const auto integrand = [&](double r) { return 2 * kPi * r * profile(r); };
  return adaptive_kronrod(integrand, edges, 1e-12, 0, 20000).value;
}

}  // namespace

double pbd_total_multiple_scattering(const Medium& medium, int depth_samples) {
  const PbdConstants c = pbd_constants(medium);
  require_samples(depth_samples);
  return radial_total(c, [&](double r) { return ms_normal(c, r, depth_samples); });
}

double pbd_total_single_scattering(const Medium& medium, int depth_samples) {
  const PbdConstants c = pbd_constants(medium);
  require_samples(depth_samples);
  return radial_total(c, [&](double r) { return ss_normal(c, r, depth_samples); });
}

double pbd_total_reflectance(const Medium& medium) {
  return pbd_total_multiple_scattering(medium) + pbd_total_single_scattering(medium);
}

}  // namespace sss
