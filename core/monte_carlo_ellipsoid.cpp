#include "monte_carlo_ellipsoid.h"

#include <algorithm>
#include <cmath>

#include "lighting/distant_light.h"
#include "mc_chunks.h"
#include "numerics/quadrature.h"
#include "sphere/first_order_curvature.h"
#include "parameter_error.h"
#include "sphere_series.h"  // Cancelled

namespace sss {
namespace {

constexpr double kDegree = M_PI / 180;

double section_radius(const Ellipsoid& e, double phi) {
  const double c = std::cos(phi), s = std::sin(phi);
  return 1 / std::sqrt(c * c / (e.a * e.a) + s * s / (e.b * e.b));
}

// t with section_arc_length(φ, t) = s, by bisection on [0, π] (s increases with t).
double section_parameter(const Ellipsoid& e, double phi, double s) {
  double lo = 0, hi = M_PI;
  for (int i = 0; i < 80; ++i) {
    const double mid = 0.5 * (lo + hi);
    (section_arc_length(e, phi, mid) < s ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}


}  // namespace

double Ellipsoid::kappa(double phi) const {
  const double c = std::cos(phi), s = std::sin(phi);
  return kappa1() * c * c + kappa2() * s * s;
}

double section_arc_length(const Ellipsoid& e, double phi, double t) {
  // ∫₀ᵗ sqrt(r_φ² cos²τ + c² sin²τ) dτ, 32-point Gauss–Legendre on each of ≤ 4 panels: the
  // integrand is analytic and varies on the scale 1 (aspect ratios to 10: ~1e-12).
  const double r = section_radius(e, phi);
  const QuadratureRule& g = gauss_legendre(32);
  const int panels = std::max(1, int(std::ceil(t / (M_PI / 4))));
  double sum = 0;
  for (int p = 0; p < panels; ++p) {
    const double a = t * p / panels, b = t * (p + 1) / panels;
    for (std::size_t i = 0; i < g.node.size(); ++i) {
      const double tau = a + 0.5 * (b - a) * (g.node[i] + 1);
      sum += 0.5 * (b - a) * g.weight[i] *
             std::sqrt(r * r * std::cos(tau) * std::cos(tau) + e.c * e.c * std::sin(tau) * std::sin(tau));
    }
  }
  return sum;
}

void ellipsoid_section_coordinates(const Ellipsoid& e, double x, double y, double z, double* s,
                                   double* phi) {
  *phi = std::atan2(std::fabs(y), std::fabs(x));
  const double r = std::hypot(x, y), rp = section_radius(e, *phi);
  const double t = std::atan2(r / rp, z / e.c);
  *s = section_arc_length(e, *phi, t);
}

double ellipsoid_patch_area(const Ellipsoid& e, double s0, double s1, double phi0, double phi1) {
  // ∫∫ |P_t × P_φ| dt dφ, P = (r_φ sin t cos φ, r_φ sin t sin φ, c cos t), the t range of each
  // φ from the arc lengths; Gauss–Legendre 24 × 24 on the patch.
  const QuadratureRule& g = gauss_legendre(24);
  double area = 0;
  for (std::size_t i = 0; i < g.node.size(); ++i) {
    const double phi = phi0 + 0.5 * (phi1 - phi0) * (g.node[i] + 1), wp = 0.5 * (phi1 - phi0) * g.weight[i];
    const double r = section_radius(e, phi);
    const double dr = r * r * r * std::sin(phi) * std::cos(phi) * (1 / (e.a * e.a) - 1 / (e.b * e.b));
    const double t0 = s0 > 0 ? section_parameter(e, phi, s0) : 0, t1 = section_parameter(e, phi, s1);
    for (std::size_t k = 0; k < g.node.size(); ++k) {
      const double t = t0 + 0.5 * (t1 - t0) * (g.node[k] + 1), wt = 0.5 * (t1 - t0) * g.weight[k];
      const double st = std::sin(t), ct = std::cos(t), sp = std::sin(phi), cp = std::cos(phi);
      const double pt[3] = {r * ct * cp, r * ct * sp, -e.c * st};
      const double pf[3] = {dr * st * cp - r * st * sp, dr * st * sp + r * st * cp, 0};
      const double cx = pt[1] * pf[2] - pt[2] * pf[1], cy = pt[2] * pf[0] - pt[0] * pf[2],
                   cz = pt[0] * pf[1] - pt[1] * pf[0];
      area += wp * wt * std::sqrt(cx * cx + cy * cy + cz * cz);
    }
  }
  return 4 * area;  // the four mirror copies of the folded patch
}

namespace {

// The point with outward normal n: x = a² n_x/λ, ..., λ = sqrt(a² n_x² + b² n_y² + c² n_z²).
void point_at_normal(const Ellipsoid& e, double nx, double ny, double nz, double p[3]) {
  const double l = std::sqrt(e.a * e.a * nx * nx + e.b * e.b * ny * ny + e.c * e.c * nz * nz);
  p[0] = e.a * e.a * nx / l;
  p[1] = e.b * e.b * ny / l;
  p[2] = e.c * e.c * nz / l;
}

// Gaussian curvature at a point: 1/(a² b² c² (x²/a⁴ + y²/b⁴ + z²/c⁴)²).
double gaussian_curvature(const Ellipsoid& e, const double p[3]) {
  const double q = p[0] * p[0] / std::pow(e.a, 4) + p[1] * p[1] / std::pow(e.b, 4) +
                   p[2] * p[2] / std::pow(e.c, 4);
  return 1 / (e.a * e.a * e.b * e.b * e.c * e.c * q * q);
}

}  // namespace

void ellipsoid_curvatures_at_normal(const Ellipsoid& e, double gamma, double phi,
                                    double* kappa_section, double* kappa_across) {
  const double n[3] = {std::sin(gamma) * std::cos(phi), std::sin(gamma) * std::sin(phi), std::cos(gamma)};
  double p[3];
  point_at_normal(e, n[0], n[1], n[2], p);
  // II(v, v) = vᵀ diag(2/a², 2/b², 2/c²) v / |∇F|, F = x²/a² + y²/b² + z²/c² − 1, for unit
  // tangents v: along the section through the z axis (in the plane of z and n) and across it.
  const double g[3] = {2 * p[0] / (e.a * e.a), 2 * p[1] / (e.b * e.b), 2 * p[2] / (e.c * e.c)};
  const double gn = std::sqrt(g[0] * g[0] + g[1] * g[1] + g[2] * g[2]);
  const double h[3] = {2 / (e.a * e.a), 2 / (e.b * e.b), 2 / (e.c * e.c)};
  // Across: the horizontal tangent ⟂ n, (−sin φ, cos φ, 0) (exactly tangent: n's azimuth).
  const double across[3] = {-std::sin(phi), std::cos(phi), 0};
  // Along: n × across.
  const double along[3] = {n[1] * across[2] - n[2] * across[1], n[2] * across[0] - n[0] * across[2],
                           n[0] * across[1] - n[1] * across[0]};
  auto form = [&](const double v[3]) {
    return (h[0] * v[0] * v[0] + h[1] * v[1] * v[1] + h[2] * v[2] * v[2]) / gn;
  };
  *kappa_section = form(along);
  *kappa_across = form(across);
}

double ellipsoid_normal_patch_area(const Ellipsoid& e, double g0, double g1, double phi0, double phi1) {
  const QuadratureRule& q = gauss_legendre(24);
  double area = 0;
  for (std::size_t i = 0; i < q.node.size(); ++i) {
    const double phi = phi0 + 0.5 * (phi1 - phi0) * (q.node[i] + 1), wp = 0.5 * (phi1 - phi0) * q.weight[i];
    for (std::size_t k = 0; k < q.node.size(); ++k) {
      const double g = g0 + 0.5 * (g1 - g0) * (q.node[k] + 1), wg = 0.5 * (g1 - g0) * q.weight[k];
      double p[3];
      point_at_normal(e, std::sin(g) * std::cos(phi), std::sin(g) * std::sin(phi), std::cos(g), p);
      area += wp * wg * std::sin(g) / gaussian_curvature(e, p);
    }
  }
  return 4 * area;
}

EllipsoidTally::EllipsoidTally(const McEllipsoidOptions& o) : o_(o) {
  for (auto [name, v] : {std::pair<const char*, double>{"a", o.shape.a}, {"b", o.shape.b}, {"c", o.shape.c}})
    require_in_range(name, v, 0.1, 1e4, "mm");
  McOptions walk = o.walk;
  directional_ = walk.light == McLight::directional;
  walk.radius_mm = std::max({o.shape.a, o.shape.b, o.shape.c});  // validate's distances only
  validate(walk);
  double shortest = INFINITY;  // the shortest half section: rings must stay on the near half
  for (double phi : {0.0, M_PI / 4, M_PI / 2})
    shortest = std::min(shortest, section_arc_length(o.shape, phi, M_PI));
  if (!directional_)
    for (double e : walk.ring_edges_mm) require_in_range("distance", e, 0.0, shortest, "mm");
  for (double s : o.sector_deg) require_in_range("sector", s, 0.0, 90.0, "deg");
  require_in_range("sector-width", o.sector_half_width_deg, 0.1, 45.0, "deg");
  setup_ = mc_setup(walk);
  setup_.radius = 0;
  setup_.axis_a = o.shape.a;
  setup_.axis_b = o.shape.b;
  setup_.axis_c = o.shape.c;
  // The rings: of arc length (pencil, mm) or of γ (directional, degrees, overlapping allowed).
  if (directional_) {
    for (double g : walk.ring_angles_deg) {
      inner_.push_back(std::max(0.0, g - 0.5 * walk.ring_width_deg));
      outer_.push_back(std::min(180.0, g + 0.5 * walk.ring_width_deg));
    }
  } else {
    const McRings rings = mc_rings(walk);
    inner_ = rings.inner_mm;
    outer_ = rings.outer_mm;
  }
  photons_.assign(walk.batches, 0);
  reflected_.assign(walk.batches, 0.0);
  patch_.assign(walk.batches, std::vector<double>(o.sector_deg.size() * inner_.size(), 0.0));
}

void EllipsoidTally::add(const sss_mc_photon& p, std::uint64_t id) {
  const std::size_t b = id % std::uint64_t(o_.walk.batches), nr = inner_.size();
  ++photons_[b];
  reflected_[b] += p.exit_weight;
  if (p.exit_distance < 0 || p.exit_weight == 0) return;
  double s = 0, phi = 0;
  if (directional_) {  // γ (degrees) and the folded azimuth of the exit's normal
    const double nx = p.exit_x / (o_.shape.a * o_.shape.a), ny = p.exit_y / (o_.shape.b * o_.shape.b),
                 nz = p.exit_z / (o_.shape.c * o_.shape.c);
    s = std::atan2(std::hypot(nx, ny), nz) / kDegree;
    phi = std::atan2(std::fabs(ny), std::fabs(nx));
  } else {
    ellipsoid_section_coordinates(o_.shape, p.exit_x, p.exit_y, p.exit_z, &s, &phi);
  }
  for (std::size_t k = 0; k < o_.sector_deg.size(); ++k) {
    if (std::fabs(phi / kDegree - o_.sector_deg[k]) > o_.sector_half_width_deg) continue;
    for (std::size_t r = 0; r < nr; ++r)
      if (s >= inner_[r] && (s < outer_[r] || ((directional_ || r + 1 == nr) && s == outer_[r])))
        patch_[b][k * nr + r] += p.exit_weight;
  }
}

void EllipsoidTally::merge(const EllipsoidTally& t) {
  for (std::size_t b = 0; b < photons_.size(); ++b) {
    photons_[b] += t.photons_[b];
    reflected_[b] += t.reflected_[b];
    for (std::size_t k = 0; k < patch_[b].size(); ++k) patch_[b][k] += t.patch_[b][k];
  }
}

McEllipsoidResult EllipsoidTally::result() const {
  const std::size_t nr = inner_.size(), ns = o_.sector_deg.size();
  McEllipsoidResult out;
  out.ring_inner_mm = inner_;
  out.ring_outer_mm = outer_;
  for (std::size_t r = 0; r < nr; ++r)
    out.ring_centre_mm.push_back(directional_ ? o_.walk.ring_angles_deg[r] : 0.5 * (inner_[r] + outer_[r]));
  // Pencil: each photon carries T0 of the unit incident power; directional: πab/N of the
  // power on the projected ellipse per unit irradiance.
  const double t0 = directional_ ? M_PI * o_.shape.a * o_.shape.b : entry_transmittance(o_.walk.eta);
  out.exitance.assign(ns, {});
  for (std::size_t k = 0; k < ns; ++k) {
    const double p0 = std::max(0.0, o_.sector_deg[k] - o_.sector_half_width_deg) * kDegree;
    const double p1 = std::min(90.0, o_.sector_deg[k] + o_.sector_half_width_deg) * kDegree;
    for (std::size_t r = 0; r < nr; ++r) {
      const double area =
          directional_ ? ellipsoid_normal_patch_area(o_.shape, inner_[r] * kDegree, outer_[r] * kDegree, p0, p1)
                       : ellipsoid_patch_area(o_.shape, inner_[r], outer_[r], p0, p1);
      std::vector<double> sums(o_.walk.batches);
      for (int b = 0; b < o_.walk.batches; ++b) sums[b] = patch_[b][k * nr + r];
      out.exitance[k].push_back(batch_estimate(photons_, sums, t0 / area));
    }
  }
  out.reflected = batch_estimate(photons_, reflected_, directional_ ? 1.0 : t0);
  for (std::uint64_t n : photons_) out.photons += n;
  return out;
}

McEllipsoidResult mc_ellipsoid_cpu(const McEllipsoidOptions& o, const McProgress& progress,
                                   const std::atomic<bool>* cancel) {
  EllipsoidTally total(o);
  const sss_mc_setup setup = total.setup();
  tally_in_chunks(o.walk.photons, total.empty_copy(), total,
                  [&](EllipsoidTally& chunk, std::uint64_t begin, std::uint64_t end) {
                    for (std::uint64_t i = begin; i < end; ++i) {
                      const std::uint64_t id = o.walk.first_photon + i;
                      chunk.add(sss_mc_trace(&setup, id), id);
                    }
                  }, progress, cancel);
  return total.result();
}

EllipsoidRules ellipsoid_rules(const McEllipsoidOptions& o, const SphereModel& model) {
  EllipsoidRules r;
  const std::size_t ns = o.sector_deg.size();
  r.mean.assign(ns, {});
  r.directional.assign(ns, {});
  if (o.walk.light == McLight::pencil) {
    auto rule = [&](double radius) {
      McOptions sphere = o.walk;
      sphere.light = McLight::pencil;
      sphere.radius_mm = radius;
      return diffusion_rings(sphere, model).model;
    };
    r.planar = rule(INFINITY);
    const std::vector<double> mean = rule(2 / (o.shape.kappa1() + o.shape.kappa2()));
    for (std::size_t k = 0; k < ns; ++k) {
      r.mean[k] = mean;
      r.directional[k] = rule(1 / o.shape.kappa(o.sector_deg[k] * kDegree));
    }
    // Rule (c): the first-order correction at the ring centres (s > 0).
    std::vector<double> centres;
    for (std::size_t i = 0; i + 1 < o.walk.ring_edges_mm.size(); ++i)
      centres.push_back(std::max(1e-3, 0.5 * (o.walk.ring_edges_mm[i] + o.walk.ring_edges_mm[i + 1])));
    const Medium medium{o.walk.sigma_s_per_mm, o.walk.sigma_a_per_mm, o.walk.eta, o.walk.g};
    const FirstOrderCurvature fo = first_order_curvature(medium, centres);
    const double h = 0.5 * (o.shape.kappa1() + o.shape.kappa2()), delta = 0.5 * (o.shape.kappa1() - o.shape.kappa2());
    r.first_order.assign(ns, {});
    for (std::size_t k = 0; k < ns; ++k)
      for (std::size_t i = 0; i < centres.size(); ++i)
        r.first_order[k].push_back(
            r.planar[i] * (1 + (h * fo.mean[i] + delta * std::cos(2 * o.sector_deg[k] * kDegree) * fo.deviator[i]) /
                                   fo.plane[i]));
    return r;
  }
  const Medium medium{o.walk.sigma_s_per_mm, o.walk.sigma_a_per_mm, o.walk.eta, o.walk.g};
  LitOptions options;
  options.model = model;
  auto lit_at = [&](double radius, double gamma) -> double {
    if (radius < min_radius_mm(medium)) return NAN;
    return lit_profiles({medium}, radius, {gamma}, options).front().exact[0];
  };
  for (double g : o.walk.ring_angles_deg) r.planar.push_back(lit_at(INFINITY, g));
  for (std::size_t k = 0; k < ns; ++k)
    for (double g : o.walk.ring_angles_deg) {
      double ks = 0, ka = 0;
      ellipsoid_curvatures_at_normal(o.shape, g * kDegree, o.sector_deg[k] * kDegree, &ks, &ka);
      r.mean[k].push_back(lit_at(2 / (ks + ka), g));
      r.directional[k].push_back(lit_at(1 / ks, g));
    }
  return r;
}

}  // namespace sss
