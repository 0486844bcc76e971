#include "monte_carlo.h"

#include "mc_chunks.h"

#include "numerics/quadrature.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "lighting/distant_light.h"
#include "numerics/quadrature.h"
#include "parameter_error.h"
#include "sphere_profile.h"
#include "sphere_series.h"

namespace sss {

static_assert(sizeof(sss_mc_setup) == 96, "sss_mc_setup layout is shared with the kernel");

void validate(const McOptions& o) {
  require_in_range("sigma-s", o.sigma_s_per_mm, Domain::kSigmaSMin, Domain::kSigmaSMax, "mm^-1");
  require_in_range("sigma-a", o.sigma_a_per_mm, 0.0, Domain::kSigmaAMax, "mm^-1");
  require_in_range("g", o.g, Domain::kGMin, Domain::kGMax, "");
  require_in_range("eta", o.eta, Domain::kEtaMin, Domain::kEtaMax, "");
  if (o.light == McLight::directional && std::isinf(o.radius_mm))
    throw ParameterError("radius", o.radius_mm,
                         "[0.001, " + format_number(Domain::kRadiusMax) +
                             " mm], finite under the directional light (the half-space has no "
                             "projected disk to light)",
                         "mm");
  if (!std::isinf(o.radius_mm))
    require_in_range("radius", o.radius_mm, 1e-3, Domain::kRadiusMax, "mm");
  if (o.photons < 1 || o.photons > (std::uint64_t{1} << 40))
    throw ParameterError("photons", double(o.photons), "[1, 2^40]", "");
  if (o.batches < 2 || o.batches > 1000)
    throw ParameterError("batches", o.batches, "[2, 1000]", "");
  if (o.light == McLight::directional) {
    if (o.ring_angles_deg.empty()) throw ParameterError("angles", 0.0, "at least 1 ring (1 angle)", "");
    for (std::size_t i = 0; i < o.ring_angles_deg.size(); ++i) {
      require_in_range("angles", o.ring_angles_deg[i], 0.0, 180.0, "degrees");
      if (i > 0 && !(o.ring_angles_deg[i] > o.ring_angles_deg[i - 1]))
        throw ParameterError("angles", o.ring_angles_deg[i], "increasing angles", "degrees");
    }
    require_in_range("ring-width", o.ring_width_deg, 1e-3, 180.0, "degrees");
  } else {
    if (o.ring_edges_mm.size() < 2) throw ParameterError("rings", double(o.ring_edges_mm.size()), "at least 1 ring (2 edges)", "");
    for (std::size_t i = 0; i < o.ring_edges_mm.size(); ++i) {
      require_in_range("distance", o.ring_edges_mm[i], 0.0,
                       std::isinf(o.radius_mm) ? 1e6 : M_PI * o.radius_mm * (1 + 1e-12), "mm");
      if (i > 0 && !(o.ring_edges_mm[i] > o.ring_edges_mm[i - 1]))
        throw ParameterError("distance", o.ring_edges_mm[i], "increasing ring edges", "mm");
    }
  }
  if (o.sigma_a_per_mm == 0 && std::isinf(o.radius_mm))
    throw ParameterError("sigma-a", 0.0,
                         "(0, 10] on the half-space: without absorption a walk's return time "
                         "has no finite mean",
                         "mm^-1");
}

sss_mc_setup mc_setup(const McOptions& o) {
  sss_mc_setup s{};
  s.sigma_s = o.sigma_s_per_mm / (1 - o.g);  // σs from σs' (g = 0: the same bits)
  s.sigma_a = o.sigma_a_per_mm;
  s.g = o.g;
  s.eta = o.eta;
  s.radius = std::isinf(o.radius_mm) ? 0.0 : o.radius_mm;
  s.roulette_threshold = o.roulette_threshold;
  s.roulette_survival = o.roulette_survival;
  s.seed_lo = std::uint32_t(o.seed);
  s.seed_hi = std::uint32_t(o.seed >> 32);
  s.max_interactions = o.max_interactions;
  s.light = o.light == McLight::directional ? SSS_MC_LIGHT_DIRECTIONAL : SSS_MC_LIGHT_PENCIL;
  return s;
}

double entry_transmittance(double eta) {
  const double r = (eta - 1) / (eta + 1);
  return 1 - r * r;
}

McRings mc_rings(const McOptions& o) {
  McRings r;
  if (o.light == McLight::pencil) {
    r.inner_mm.assign(o.ring_edges_mm.begin(), o.ring_edges_mm.end() - 1);
    r.outer_mm.assign(o.ring_edges_mm.begin() + 1, o.ring_edges_mm.end());
    return r;
  }
  const double mm_per_degree = o.radius_mm * M_PI / 180;
  for (const double a : o.ring_angles_deg) {
    r.inner_mm.push_back(mm_per_degree * std::max(0.0, a - 0.5 * o.ring_width_deg));
    r.outer_mm.push_back(mm_per_degree * std::min(180.0, a + 0.5 * o.ring_width_deg));
  }
  return r;
}

void McTally::resize(int b, std::size_t rings) {
  batches = b;
  photons.assign(b, 0);
  ring_weight.assign(b, std::vector<double>(rings, 0.0));
  reflected.assign(b, 0.0);
  absorbed.assign(b, 0.0);
  lost.assign(b, 0.0);
  roulette.assign(b, 0.0);
  specular.assign(b, 0.0);
}

void McTally::add(const sss_mc_photon& p, std::uint64_t index, const McRings& rings) {
  const std::size_t b = index % std::uint64_t(batches);
  ++photons[b];
  reflected[b] += p.exit_weight;
  absorbed[b] += p.absorbed;
  lost[b] += p.lost;
  roulette[b] += p.roulette;
  specular[b] += p.specular;
  const double s = p.exit_distance, last = rings.outer_mm.back();
  if (s < rings.inner_mm.front() || s > last) return;
  // The rings with inner ≤ s < outer; those ending at the last edge include it: unscattered
  // pencil photons leave exactly at π R0.
  const auto& outer = rings.outer_mm;
  const auto first = s == last ? std::lower_bound(outer.begin(), outer.end(), s)
                               : std::upper_bound(outer.begin(), outer.end(), s);
  const auto end = std::upper_bound(rings.inner_mm.begin(), rings.inner_mm.end(), s);
  for (std::size_t i = std::size_t(first - outer.begin()); i < std::size_t(end - rings.inner_mm.begin()); ++i)
    ring_weight[b][i] += p.exit_weight;
}

void McTally::merge(const McTally& o) {
  if (batches == 0) {
    *this = o;
    return;
  }
  for (int b = 0; b < batches; ++b) {
    photons[b] += o.photons[b];
    reflected[b] += o.reflected[b];
    absorbed[b] += o.absorbed[b];
    lost[b] += o.lost[b];
    roulette[b] += o.roulette[b];
    specular[b] += o.specular[b];
    for (std::size_t i = 0; i < ring_weight[b].size(); ++i) ring_weight[b][i] += o.ring_weight[b][i];
  }
}

double ring_area_mm2(double radius, double inner, double outer) {
  if (std::isinf(radius)) return M_PI * (outer * outer - inner * inner);
  // cos θ1 − cos θ2 = 2 sin((θ1+θ2)/2) sin((θ2−θ1)/2): no cancellation for thin rings.
  const double t1 = inner / radius, t2 = outer / radius;
  return 2 * M_PI * radius * radius * 2 * std::sin(0.5 * (t1 + t2)) * std::sin(0.5 * (t2 - t1));
}

namespace {

McEstimate over_batches(const McTally& t, const std::vector<double>& sums, double scale) {
  return batch_estimate(t.photons, sums, scale);
}

}  // namespace

McEstimate batch_estimate(const std::vector<std::uint64_t>& photons,
                          const std::vector<double>& sums, double scale) {
  const std::size_t n = photons.size();
  std::vector<double> means(n);
  double mean = 0;
  for (std::size_t b = 0; b < n; ++b) {
    means[b] = photons[b] ? scale * sums[b] / double(photons[b]) : 0.0;
    mean += means[b] / double(n);
  }
  double var = 0;
  for (double m : means) var += (m - mean) * (m - mean);
  return {mean, std::sqrt(var / double(n - 1) / double(n))};
}

McResult mc_estimate(const McOptions& o, const McTally& t) {
  McResult r;
  const bool directional = o.light == McLight::directional;
  const double t0 = entry_transmittance(o.eta);
  // What a photon carries: pencil, T0 of the unit incident power; directional, 1/N of the
  // power on the disk, so fractions are per photon and exitance per unit irradiance takes
  // π R0² per photon.
  const double fraction = directional ? 1 : t0;
  const double ring_power = directional ? M_PI * o.radius_mm * o.radius_mm : t0;
  for (int b = 0; b < t.batches; ++b) r.photons += t.photons[b];
  const McRings rings = mc_rings(o);
  for (std::size_t i = 0; i < rings.inner_mm.size(); ++i) {
    const double a = rings.inner_mm[i], c = rings.outer_mm[i];
    r.ring_inner_mm.push_back(a);
    r.ring_outer_mm.push_back(c);
    r.ring_centre_mm.push_back(0.5 * (a + c));
    if (directional) r.ring_angle_deg.push_back(o.ring_angles_deg[i]);
    std::vector<double> sums(t.batches);
    for (int b = 0; b < t.batches; ++b) sums[b] = t.ring_weight[b][i];
    r.exitance.push_back(over_batches(t, sums, ring_power / ring_area_mm2(o.radius_mm, a, c)));
  }
  r.reflected = over_batches(t, t.reflected, fraction);
  r.absorbed = over_batches(t, t.absorbed, fraction);
  r.lost = over_batches(t, t.lost, fraction);
  r.roulette_balance = over_batches(t, t.roulette, fraction);
  r.specular = directional ? over_batches(t, t.specular, 1) : McEstimate{1 - t0, 0};
  return r;
}

DiffusionRings diffusion_rings(const McOptions& o, const SphereModel& model,
                               const std::vector<RendererColumn>& renderer) {
  // 8-point Gauss–Legendre nodes and weights on [−1, 1].
  static const double kNode[4] = {0.1834346424956498, 0.5255324099163290, 0.7966664774136267,
                                  0.9602898564975363};
  static const double kWeight[4] = {0.3626837833783620, 0.3137066458778873, 0.2223810344533745,
                                    0.1012285362903763};
  const Medium m{o.sigma_s_per_mm, o.sigma_a_per_mm, o.eta, o.g};
  const McRings rings = mc_rings(o);
  const std::size_t count = rings.inner_mm.size();
  DiffusionRings d;
  d.exact.assign(count, NAN);
  d.dipole.assign(count, NAN);
  d.model.assign(count, NAN);
  d.which = model;
  validate(m);
  if (!std::isinf(o.radius_mm) && o.radius_mm < min_radius_mm(m) * (1 - 4 * 2.220446049250313e-16)) {
    d.note = "no sphere solution: R0 < 1.01 z0 = " + format_number(min_radius_mm(m)) + " mm";
    return d;
  }
  std::vector<double> s, element;
  for (std::size_t i = 0; i < count; ++i) {
    const double a = rings.inner_mm[i], c = rings.outer_mm[i];
    for (int k = 0; k < 8; ++k) {
      const double x = k < 4 ? -kNode[3 - k] : kNode[k - 4];
      const double w = k < 4 ? kWeight[3 - k] : kWeight[k - 4];
      const double t = 0.5 * (a + c) + 0.5 * (c - a) * x;
      s.push_back(t);
      // Area element per unit distance: 2π R0 sin(s/R0), or 2π ρ.
      element.push_back(w * (std::isinf(o.radius_mm) ? t : o.radius_mm * std::sin(t / o.radius_mm)));
    }
  }
  // The models at the nodes, and the factor that makes them what the Monte Carlo measures.
  std::vector<double> exact, dipole, chosen;
  std::vector<NamedColumn> planar;
  std::vector<double> planar_element = element;  // the renderer columns' nodes per ring
  double scale = 1;
  if (o.light == McLight::pencil) {
    planar = renderer_pencil_columns(m, o.radius_mm, s, renderer);
    Profile p = sphere_profile(m, o.radius_mm, s);
    scale = entry_transmittance(o.eta) * p.quantities.albedo;
    exact = std::move(p.exact);
    dipole = std::move(p.dipole);
    if (model != SphereModel{}) {
      ProfileOptions po;
      po.model = model;
      po.dipoles = false;
      chosen = sphere_profile(m, o.radius_mm, s, po).exact;
    }
  } else {  // B/E0 at γ = s/R0, already per unit irradiance (PHYSICS.md §7)
    std::vector<double> angles_deg;
    for (const double t : s) angles_deg.push_back(t / o.radius_mm * (180 / M_PI));
    // The renderer models' B/E0 is a 2-D integral per angle: 4-point Gauss–Legendre per
    // ring, exact to degree 7 in γ, where B varies on the rings' scale at most.
    if (!renderer.empty()) {
      const QuadratureRule& gl4 = gauss_legendre(4);
      std::vector<double> angles4;
      planar_element.clear();
      for (std::size_t i = 0; i < count; ++i)
        for (std::size_t k = 0; k < 4; ++k) {
          const double a = rings.inner_mm[i], c = rings.outer_mm[i];
          const double t = 0.5 * (a + c) + 0.5 * (c - a) * gl4.node[k];
          angles4.push_back(t / o.radius_mm * (180 / M_PI));
          planar_element.push_back(gl4.weight[k] * o.radius_mm * std::sin(t / o.radius_mm));
        }
      planar = renderer_lit_columns(m, o.radius_mm, angles4, renderer);
    }
    LitProfile p = lit_profile(m, o.radius_mm, angles_deg);
    exact = std::move(p.exact);
    dipole = std::move(p.dipole);
    if (model != SphereModel{}) {
      LitOptions lo;
      lo.model = model;
      chosen = lit_profile(m, o.radius_mm, angles_deg, lo).exact;
    }
  }
  if (chosen.empty()) chosen = exact;
  const std::size_t per_ring = count ? planar_element.size() / count : 0;
  for (const NamedColumn& c : planar) {
    NamedColumn ring{c.column, c.name, std::vector<double>(count)};
    for (std::size_t i = 0; i < count; ++i) {
      double v = 0, area = 0;
      for (std::size_t k = 0; k < per_ring; ++k) {
        v += planar_element[per_ring * i + k] * c.values[per_ring * i + k];
        area += planar_element[per_ring * i + k];
      }
      ring.values[i] = scale * v / area;
    }
    d.renderer.push_back(std::move(ring));
  }
  for (std::size_t i = 0; i < count; ++i) {
    double e = 0, dp = 0, ch = 0, area = 0;
    for (int k = 0; k < 8; ++k) {
      const std::size_t j = 8 * i + k;
      e += element[j] * exact[j];
      dp += element[j] * dipole[j];
      ch += element[j] * chosen[j];
      area += element[j];
    }
    d.exact[i] = scale * e / area;
    d.dipole[i] = scale * dp / area;
    d.model[i] = scale * ch / area;
  }
  return d;
}

McTally mc_run_cpu(const McOptions& o, const McProgress& progress,
                   const std::atomic<bool>* cancel) {
  validate(o);
  const sss_mc_setup setup = mc_setup(o);
  const McRings rings = mc_rings(o);
  McTally empty;
  empty.resize(o.batches, rings.inner_mm.size());
  McTally total = empty;
  tally_in_chunks(o.photons, empty, total, [&](McTally& chunk, std::uint64_t begin,
                                               std::uint64_t end) {
    for (std::uint64_t i = begin; i < end; ++i) {
      const std::uint64_t id = o.first_photon + i;
      chunk.add(sss_mc_trace(&setup, id), id, rings);
    }
  }, progress, cancel);
  return total;
}

}  // namespace sss
