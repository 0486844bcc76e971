#include "monte_carlo_environment.h"

#include <algorithm>
#include <cmath>

#include "lighting/spherical_harmonics.h"
#include "mc_chunks.h"
#include "parameter_error.h"
#include "sphere_series.h"  // Cancelled

namespace sss {
namespace {

constexpr double kDegree = M_PI / 180;

struct Vec {
  double x, y, z;
};
Vec direction(double theta, double phi) {
  return {std::sin(theta) * std::cos(phi), std::sin(theta) * std::sin(phi), std::cos(theta)};
}

// The discrete part of the light's distribution: suns first, then the grid's cells.
struct Sampler {
  std::vector<double> cumulative;  // normalised, increasing, last 1
  std::vector<Vec> sun;            // sun directions
  std::vector<double> sun_irradiance;
  std::size_t gw = 0, gh = 0;
  double total = 0;  // Σ E_s + Σ_cells |L(centre)| ΔΩ
  const Environment* env = nullptr;
  std::size_t channel = 0;
  std::vector<double> basis;

  double smooth_radiance(const Vec& d, std::vector<double>& y) const {
    real_sh(env->lmax, d.x, d.y, d.z, y);
    double v = 0;
    for (std::size_t k = 0; k < y.size(); ++k) v += env->radiance_sh[k][channel] * y[k];
    return v;
  }
};

Sampler make_sampler(const McEnvironmentOptions& o) {
  Sampler s;
  s.env = &o.environment;
  s.channel = o.channel;
  s.gw = o.grid_width;
  s.gh = o.grid_height;
  std::vector<double> weight;
  for (const EnvironmentSun& sun : o.environment.suns) {
    s.sun.push_back(direction(sun.theta_deg * kDegree, sun.phi_deg * kDegree));
    s.sun_irradiance.push_back(sun.irradiance[o.channel]);
    weight.push_back(std::max(0.0, sun.irradiance[o.channel]));
  }
  bool smooth = false;
  for (const Rgb& v : o.environment.radiance_sh) smooth |= v[o.channel] != 0;
  std::vector<double> y;
  for (std::size_t j = 0; j < s.gh; ++j)
    for (std::size_t i = 0; i < s.gw; ++i) {
      if (!smooth) {
        weight.push_back(0);
        continue;
      }
      const double t0 = M_PI * j / s.gh, t1 = M_PI * (j + 1) / s.gh;
      const double solid = (2 * M_PI / s.gw) * (std::cos(t0) - std::cos(t1));
      const Vec c = direction(0.5 * (t0 + t1), -M_PI + (i + 0.5) * 2 * M_PI / s.gw);
      weight.push_back(std::fabs(s.smooth_radiance(c, y)) * solid);
    }
  for (double w : weight) s.total += w;
  if (!(s.total > 0))
    throw EnvironmentError("--env " + o.environment.description + ": no light in channel " +
                           std::string(1, "rgb"[o.channel]));
  double run = 0;
  for (double w : weight) s.cumulative.push_back(run += w / s.total);
  s.cumulative.back() = 1;
  return s;
}

// Draws the light's direction and the photon's weight factor L(ω)/p(ω) (units: irradiance).
struct Drawn {
  Vec omega;
  double factor;
};
Drawn draw(const Sampler& s, sss_rng* r, std::vector<double>& y) {
  const double u = sss_uniform(r);
  const std::size_t k = std::min<std::size_t>(
      s.cumulative.size() - 1,
      std::size_t(std::upper_bound(s.cumulative.begin(), s.cumulative.end(), u) - s.cumulative.begin()));
  const double p = s.cumulative[k] - (k ? s.cumulative[k - 1] : 0.0);
  if (k < s.sun.size()) return {s.sun[k], s.sun_irradiance[k] / p};
  const std::size_t cell = k - s.sun.size(), i = cell % s.gw, j = cell / s.gw;
  const double c0 = std::cos(M_PI * j / s.gh), c1 = std::cos(M_PI * (j + 1) / s.gh);
  const double mu = c0 + (c1 - c0) * sss_uniform(r);
  const double phi = -M_PI + (i + sss_uniform(r)) * 2 * M_PI / s.gw;
  const double st = std::sqrt(std::max(0.0, 1 - mu * mu));
  const Vec w = {st * std::cos(phi), st * std::sin(phi), mu};
  const double solid = (2 * M_PI / s.gw) * (c0 - c1);
  return {w, s.smooth_radiance(w, y) * solid / p};  // density p/ΔΩ in the cell
}

// The exit normal at γ, ψ about ω.
Vec turn(const Vec& w, double gamma, double psi) {
  // A frame (t1, t2, ω): t1 ⟂ ω from the axis least aligned with it.
  Vec a = std::fabs(w.x) < 0.9 ? Vec{1, 0, 0} : Vec{0, 1, 0};
  Vec t1 = {a.y * w.z - a.z * w.y, a.z * w.x - a.x * w.z, a.x * w.y - a.y * w.x};
  const double n = std::sqrt(t1.x * t1.x + t1.y * t1.y + t1.z * t1.z);
  t1 = {t1.x / n, t1.y / n, t1.z / n};
  const Vec t2 = {w.y * t1.z - w.z * t1.y, w.z * t1.x - w.x * t1.z, w.x * t1.y - w.y * t1.x};
  const double s = std::sin(gamma), c = std::cos(gamma);
  return {s * std::cos(psi) * t1.x + s * std::sin(psi) * t2.x + c * w.x,
          s * std::cos(psi) * t1.y + s * std::sin(psi) * t2.y + c * w.y,
          s * std::cos(psi) * t1.z + s * std::sin(psi) * t2.z + c * w.z};
}

struct Tally {
  std::vector<std::uint64_t> photons;
  std::vector<std::vector<double>> patch;  // [batch][patch]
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

McEnvironmentResult mc_environment_cpu(const McEnvironmentOptions& options,
                                       const McProgress& progress,
                                       const std::atomic<bool>* cancel) {
  McOptions walk = options.walk;
  walk.light = McLight::directional;
  if (walk.ring_angles_deg.empty()) walk.ring_angles_deg = {0};  // unused: the patches tally
  validate(walk);
  for (auto [name, v] : {std::pair<const char*, std::size_t>{"width", options.width},
                         {"height", options.height}})
    if (v < 1 || v > 1024) throw ParameterError(name, double(v), "[1, 1024]", "");
  const Sampler sampler = make_sampler(options);
  const sss_mc_setup setup = mc_setup(walk);
  const std::size_t w = options.width, h = options.height, patches = w * h;
  const double radius = walk.radius_mm;
  Tally empty;
  empty.resize(walk.batches, patches);
  Tally total = empty;
  tally_in_chunks(walk.photons, empty, total, [&](Tally& chunk, std::uint64_t begin,
                                                  std::uint64_t end) {
    std::vector<double> y;
    for (std::uint64_t i = begin; i < end; ++i) {
      const std::uint64_t id = walk.first_photon + i;
      const sss_mc_photon p = sss_mc_trace(&setup, id);
      sss_rng r;  // the environment's own stream: the walk's draws are untouched
      sss_rng_init(&r, id, setup.seed_lo ^ 0x9E3779B9u, setup.seed_hi ^ 0x7F4A7C15u);
      const Drawn d = draw(sampler, &r, y);
      const std::size_t b = id % std::uint64_t(walk.batches);
      ++chunk.photons[b];
      const double weight = d.factor * p.exit_weight;
      chunk.reflected[b] += weight;
      if (p.exit_distance < 0 || p.exit_weight == 0) continue;
      const Vec n = turn(d.omega, p.exit_distance / radius, 2 * M_PI * sss_uniform(&r));
      const double theta = std::acos(std::clamp(n.z, -1.0, 1.0));
      const double phi = std::atan2(n.y, n.x);
      const std::size_t j = std::min(h - 1, std::size_t(theta / M_PI * double(h)));
      const std::size_t col = std::min(w - 1, std::size_t((phi + M_PI) / (2 * M_PI) * double(w)));
      chunk.patch[b][j * w + col] += weight;
    }
  }, progress, cancel);

  McEnvironmentResult out;
  out.power = M_PI * radius * radius * sampler.total;
  // Each photon: power πR0² × factor (the factor's mean is Σ E_s + ∫ L dω).
  for (std::size_t j = 0; j < h; ++j)
    for (std::size_t i = 0; i < w; ++i) {
      out.theta_deg.push_back((j + 0.5) * 180.0 / double(h));
      out.phi_deg.push_back(-180.0 + (i + 0.5) * 360.0 / double(w));
      const double t0 = M_PI * double(j) / double(h), t1 = M_PI * double(j + 1) / double(h);
      const double area = radius * radius * (2 * M_PI / double(w)) * (std::cos(t0) - std::cos(t1));
      std::vector<double> sums(walk.batches);
      for (int b = 0; b < walk.batches; ++b) sums[b] = total.patch[b][j * w + i];
      out.exitance.push_back(batch_estimate(total.photons, sums, M_PI * radius * radius / area));
    }
  double mean_factor_power = 0;  // Σ E_s + ∫ L dω (signed), for the reflected fraction
  for (double e : sampler.sun_irradiance) mean_factor_power += e;
  if (!options.environment.radiance_sh.empty())
    mean_factor_power += std::sqrt(4 * M_PI) * options.environment.radiance_sh[0][options.channel];
  out.reflected = batch_estimate(total.photons, total.reflected, 1 / mean_factor_power);
  for (std::uint64_t n : total.photons) out.photons += n;
  return out;
}

}  // namespace sss
