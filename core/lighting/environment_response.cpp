#include "lighting/environment_response.h"

#include <algorithm>
#include <cmath>
#include <numeric>

#include "lighting/spherical_harmonics.h"
#include "numerics/quadrature.h"

namespace sss {
namespace {

constexpr double kDegree = M_PI / 180;

struct Projection {
  ZonalColumns columns;
  std::vector<std::vector<double>> beta;
};

// β_l = 2π Σ w_i B(t_i) P_l(t_i), n nodes on each panel of [−1, 1] between kZonalBreaks.
Projection project(const ZonalColumnsFn& fn, int lmax, std::size_t n) {
  const QuadratureRule& g = gauss_legendre(n);
  std::vector<double> t, w;  // t decreasing, so that γ = acos t increases
  constexpr std::size_t panels = sizeof kZonalBreaks / sizeof kZonalBreaks[0] - 1;
  for (std::size_t p = panels; p-- > 0;) {
    const double a = kZonalBreaks[p], b = kZonalBreaks[p + 1];
    for (std::size_t i = 0; i < n; ++i) {
      const std::size_t k = n - 1 - i;
      t.push_back(a + 0.5 * (b - a) * (g.node[k] + 1));
      w.push_back(0.5 * (b - a) * g.weight[k]);
    }
  }
  std::vector<double> angles(t.size());
  for (std::size_t i = 0; i < t.size(); ++i) angles[i] = std::acos(t[i]) / kDegree;
  Projection p;
  p.columns = fn(angles);
  p.beta.assign(p.columns.names.size(), std::vector<double>(lmax + 1, 0.0));
  for (std::size_t i = 0; i < t.size(); ++i) {
    double previous = 0, legendre = 1;  // P_{l−1}(t), P_l(t)
    for (int l = 0; l <= lmax; ++l) {
      if (l > 0) {
        const double next = ((2 * l - 1) * t[i] * legendre - (l - 1) * previous) / l;
        previous = legendre;
        legendre = next;
      }
      for (std::size_t c = 0; c < p.beta.size(); ++c)
        p.beta[c][l] += 2 * M_PI * w[i] * p.columns.values[c][i] * legendre;
    }
  }
  // The columns' own errors, integrated: |Δβ_l| ≤ 2π Σ w_i err_i (|P_l| ≤ 1).
  for (std::size_t c = 0; c < p.beta.size(); ++c) {
    double e = 0;
    for (std::size_t i = 0; i < t.size(); ++i) e += 2 * M_PI * w[i] * p.columns.errors[c][i];
    p.columns.errors[c].assign(1, e);
  }
  return p;
}

}  // namespace

ZonalCoefficients zonal_coefficients(const ZonalColumnsFn& columns, int lmax, std::size_t nodes) {
  const Projection fine = project(columns, lmax, nodes);
  const Projection coarse = project(columns, lmax, std::max<std::size_t>(nodes / 2, 2));
  ZonalCoefficients z;
  z.names = fine.columns.names;
  z.beta = fine.beta;
  z.error.assign(z.beta.size(), std::vector<double>(lmax + 1, 0.0));
  for (std::size_t c = 0; c < z.beta.size(); ++c)
    for (int l = 0; l <= lmax; ++l)
      z.error[c][l] = std::fabs(fine.beta[c][l] - coarse.beta[c][l]) + fine.columns.errors[c][0];
  return z;
}

EnvironmentMap environment_map(const Environment& env, std::size_t channel,
                               const ZonalColumnsFn& columns, std::size_t width,
                               std::size_t height) {
  EnvironmentMap map;
  map.width = width;
  map.height = height;
  const std::size_t pixels = width * height;
  std::vector<double> nx(pixels), ny(pixels), nz(pixels);
  for (std::size_t j = 0; j < height; ++j)
    for (std::size_t i = 0; i < width; ++i) {
      const double theta = (j + 0.5) * 180.0 / height, phi = -180.0 + (i + 0.5) * 360.0 / width;
      map.theta_deg.push_back(theta);
      map.phi_deg.push_back(phi);
      const std::size_t k = j * width + i;
      nx[k] = std::sin(theta * kDegree) * std::cos(phi * kDegree);
      ny[k] = std::sin(theta * kDegree) * std::sin(phi * kDegree);
      nz[k] = std::cos(theta * kDegree);
    }
  // The smooth part: Σ_l β_l Σ_m L_lm Y_lm(n), where the environment has any.
  bool smooth = false;
  for (const Rgb& v : env.radiance_sh) smooth |= v[channel] != 0;
  auto allocate = [&](const std::vector<std::string>& names) {
    if (!map.names.empty()) return;
    map.names = names;
    map.values.assign(names.size(), std::vector<double>(pixels, 0.0));
    map.errors.assign(names.size(), std::vector<double>(pixels, 0.0));
  };
  if (smooth) {
    const ZonalCoefficients z = zonal_coefficients(columns, env.lmax + 2);
    allocate(z.names);
    std::vector<double> y;
    for (std::size_t k = 0; k < pixels; ++k) {
      real_sh(env.lmax, nx[k], ny[k], nz[k], y);
      for (int l = 0; l <= env.lmax; ++l) {
        double band = 0;
        for (int m = -l; m <= l; ++m) band += env.radiance_sh[sh_index(l, m)][channel] * y[sh_index(l, m)];
        for (std::size_t c = 0; c < map.names.size(); ++c) {
          map.values[c][k] += z.beta[c][l] * band;
          map.errors[c][k] += z.error[c][l] * std::fabs(band);
        }
      }
    }
    // The orders the environment left out: their rms radiance times the largest |β| just
    // above (an estimate: β falls beyond).
    for (std::size_t c = 0; c < map.names.size(); ++c) {
      const double beta_above =
          std::max(std::fabs(z.beta[c][env.lmax + 1]), std::fabs(z.beta[c][env.lmax + 2]));
      for (std::size_t k = 0; k < pixels; ++k)
        map.errors[c][k] += beta_above * env.truncation_rms[channel];
    }
  }
  // The suns: the columns at each pixel's angle from the sun, exactly.
  for (const EnvironmentSun& s : env.suns) {
    const double e = s.irradiance[channel];
    if (e == 0) continue;
    const double sx = std::sin(s.theta_deg * kDegree) * std::cos(s.phi_deg * kDegree);
    const double sy = std::sin(s.theta_deg * kDegree) * std::sin(s.phi_deg * kDegree);
    const double sz = std::cos(s.theta_deg * kDegree);
    std::vector<double> gamma(pixels);
    for (std::size_t k = 0; k < pixels; ++k)
      gamma[k] = std::acos(std::clamp(nx[k] * sx + ny[k] * sy + nz[k] * sz, -1.0, 1.0)) / kDegree;
    std::vector<std::size_t> order(pixels);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return gamma[a] < gamma[b]; });
    std::vector<double> unique;
    std::vector<std::size_t> slot(pixels);
    for (std::size_t k : order) {
      if (unique.empty() || gamma[k] != unique.back()) unique.push_back(gamma[k]);
      slot[k] = unique.size() - 1;
    }
    const ZonalColumns at = columns(unique);
    allocate(at.names);
    for (std::size_t c = 0; c < map.names.size(); ++c)
      for (std::size_t k = 0; k < pixels; ++k) {
        map.values[c][k] += e * at.values[c][slot[k]];
        map.errors[c][k] += e * at.errors[c][slot[k]];
      }
  }
  if (map.names.empty()) allocate(columns({0.0}).names);  // a dark environment: zeros
  return map;
}

}  // namespace sss
