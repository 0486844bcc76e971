#include "monte_carlo_ellipsoid.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <mutex>
#include <thread>

#include "numerics/quadrature.h"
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

struct Tally {
  std::vector<std::uint64_t> photons;
  std::vector<std::vector<double>> patch;  // [batch][sector · rings + ring]
  std::vector<double> reflected;
  void resize(int batches, std::size_t patches) {
    photons.assign(batches, 0);
    patch.assign(batches, std::vector<double>(patches, 0.0));
    reflected.assign(batches, 0.0);
  }
  void merge(const Tally& o) {
    for (std::size_t b = 0; b < photons.size(); ++b) {
      photons[b] += o.photons[b];
      reflected[b] += o.reflected[b];
      for (std::size_t k = 0; k < patch[b].size(); ++k) patch[b][k] += o.patch[b][k];
    }
  }
};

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

McEllipsoidResult mc_ellipsoid_cpu(const McEllipsoidOptions& o, const McProgress& progress,
                                   const std::atomic<bool>* cancel) {
  for (auto [name, v] : {std::pair<const char*, double>{"a", o.shape.a}, {"b", o.shape.b}, {"c", o.shape.c}})
    require_in_range(name, v, 0.1, 1e4, "mm");
  McOptions walk = o.walk;
  walk.light = McLight::pencil;
  walk.radius_mm = std::max({o.shape.a, o.shape.b, o.shape.c});  // validate's distances only
  validate(walk);
  double shortest = INFINITY;  // the shortest half section: rings must stay on the near half
  for (double phi : {0.0, M_PI / 4, M_PI / 2})
    shortest = std::min(shortest, section_arc_length(o.shape, phi, M_PI));
  for (double e : walk.ring_edges_mm) require_in_range("distance", e, 0.0, shortest, "mm");
  for (double s : o.sector_deg) require_in_range("sector", s, 0.0, 90.0, "deg");
  require_in_range("sector-width", o.sector_half_width_deg, 0.1, 45.0, "deg");
  sss_mc_setup setup = mc_setup(walk);
  setup.radius = 0;
  setup.axis_a = o.shape.a;
  setup.axis_b = o.shape.b;
  setup.axis_c = o.shape.c;
  const McRings rings = mc_rings(walk);
  const std::size_t nr = rings.inner_mm.size(), ns = o.sector_deg.size();
  const unsigned threads = std::max(1u, std::thread::hardware_concurrency());
  constexpr std::uint64_t kChunk = 4096;
  std::atomic<std::uint64_t> next{0}, done{0};
  std::mutex mutex;
  std::map<std::uint64_t, Tally> finished;
  std::uint64_t next_merge = 0;
  Tally total;
  total.resize(walk.batches, ns * nr);
  auto work = [&] {
    for (;;) {
      if (cancel && cancel->load(std::memory_order_relaxed)) break;
      const std::uint64_t begin = next.fetch_add(kChunk);
      if (begin >= walk.photons) break;
      const std::uint64_t end = std::min(walk.photons, begin + kChunk);
      Tally chunk;
      chunk.resize(walk.batches, ns * nr);
      for (std::uint64_t i = begin; i < end; ++i) {
        const std::uint64_t id = walk.first_photon + i;
        const sss_mc_photon p = sss_mc_trace(&setup, id);
        const std::size_t b = id % std::uint64_t(walk.batches);
        ++chunk.photons[b];
        chunk.reflected[b] += p.exit_weight;
        if (p.exit_distance < 0 || p.exit_weight == 0) continue;
        double s = 0, phi = 0;
        ellipsoid_section_coordinates(o.shape, p.exit_x, p.exit_y, p.exit_z, &s, &phi);
        for (std::size_t k = 0; k < ns; ++k) {
          if (std::fabs(phi / kDegree - o.sector_deg[k]) > o.sector_half_width_deg) continue;
          for (std::size_t r = 0; r < nr; ++r)
            if (s >= rings.inner_mm[r] && (s < rings.outer_mm[r] || (r + 1 == nr && s == rings.outer_mm[r])))
              chunk.patch[b][k * nr + r] += p.exit_weight;
        }
      }
      const std::uint64_t now = done.fetch_add(end - begin) + (end - begin);
      std::lock_guard<std::mutex> lock(mutex);
      finished.emplace(begin / kChunk, std::move(chunk));
      for (auto first = finished.begin(); first != finished.end() && first->first == next_merge;
           first = finished.erase(first), ++next_merge)
        total.merge(first->second);
      if (progress) progress(now, walk.photons);
    }
  };
  std::vector<std::thread> pool;
  for (unsigned k = 1; k < threads; ++k) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  if (cancel && cancel->load()) throw Cancelled();

  McEllipsoidResult out;
  out.ring_inner_mm = rings.inner_mm;
  out.ring_outer_mm = rings.outer_mm;
  for (std::size_t r = 0; r < nr; ++r) out.ring_centre_mm.push_back(0.5 * (rings.inner_mm[r] + rings.outer_mm[r]));
  const double t0 = entry_transmittance(walk.eta);  // each photon carries T0 of unit power
  out.exitance.assign(ns, {});
  for (std::size_t k = 0; k < ns; ++k) {
    const double p0 = std::max(0.0, o.sector_deg[k] - o.sector_half_width_deg) * kDegree;
    const double p1 = std::min(90.0, o.sector_deg[k] + o.sector_half_width_deg) * kDegree;
    for (std::size_t r = 0; r < nr; ++r) {
      const double area = ellipsoid_patch_area(o.shape, rings.inner_mm[r], rings.outer_mm[r], p0, p1);
      std::vector<double> sums(walk.batches);
      for (int b = 0; b < walk.batches; ++b) sums[b] = total.patch[b][k * nr + r];
      out.exitance[k].push_back(batch_estimate(total.photons, sums, t0 / area));
    }
  }
  out.reflected = batch_estimate(total.photons, total.reflected, t0);
  for (std::uint64_t n : total.photons) out.photons += n;
  return out;
}

}  // namespace sss
