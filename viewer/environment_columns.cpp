#include "environment_columns.h"

#include <algorithm>
#include <cmath>

#include "numerics/quadrature.h"
#include "optics/fresnel.h"

namespace sss {

ZonalColumnsFn lit_zonal_columns(const Medium& medium, double radius_mm, const LitOptions& options,
                                 const std::vector<RendererColumn>& renderer) {
  // Wrap shading's scale: the half-space's total diffuse reflectance (local at γ = 0 over
  // the normal transmittance) times the cosine-weighted mean transmittance T̄, so that it
  // returns what `local` returns under uniform light.
  const double total = lit_profiles({medium}, INFINITY, {0.0}, options).front().local[0] /
                       normal_transmittance(medium.eta);
  double mean_transmittance = 0;
  const QuadratureRule& g = gauss_legendre(64);
  for (std::size_t i = 0; i < g.node.size(); ++i) {
    const double mu = 0.5 * (g.node[i] + 1);
    mean_transmittance += g.weight[i] * mu * fresnel_transmittance_in(medium.eta, mu);
  }
  const double wrap_scale = total * mean_transmittance;
  return [=](const std::vector<double>& angles) {
    const LitProfile p = lit_profiles({medium}, radius_mm, angles, options).front();
    ZonalColumns z;
    const std::vector<double> none(angles.size(), 0.0);
    std::vector<double> wrap;
    for (double a : angles) {
      const double t = std::cos(a * M_PI / 180);
      wrap.push_back(wrap_scale * std::max(0.0, t + kWrap) / ((1 + kWrap) * (1 + kWrap)));
    }
    z.names = {"exact", "dipole", "local", "wrap"};
    z.values = {p.exact, p.dipole, p.local, wrap};
    z.errors = {p.exact_error, none, none, none};
    LitColumnOptions lo;
    lo.tolerance = std::max(options.tolerance, 1e-6);
    for (NamedColumn& c : renderer_lit_columns(medium, radius_mm, angles, renderer, lo)) {
      z.names.push_back(c.name);
      z.values.push_back(std::move(c.values));
      z.errors.push_back(none);
    }
    return z;
  };
}

EnvironmentMap patch_averaged_map(const Environment& env, std::size_t channel,
                                  const ZonalColumnsFn& columns, std::size_t width,
                                  std::size_t height, std::size_t sub) {
  const EnvironmentMap fine = environment_map(env, channel, columns, width * sub, height * sub);
  EnvironmentMap out;
  out.width = width;
  out.height = height;
  out.names = fine.names;
  out.values.assign(fine.names.size(), std::vector<double>(width * height, 0.0));
  out.errors = out.values;
  const std::size_t fw = width * sub, fh = height * sub;
  for (std::size_t j = 0; j < height; ++j)
    for (std::size_t i = 0; i < width; ++i) {
      out.theta_deg.push_back((j + 0.5) * 180.0 / double(height));
      out.phi_deg.push_back(-180.0 + (i + 0.5) * 360.0 / double(width));
      double total = 0;
      for (std::size_t jj = j * sub; jj < (j + 1) * sub; ++jj) {
        const double solid = std::cos(M_PI * double(jj) / double(fh)) -
                             std::cos(M_PI * double(jj + 1) / double(fh));  // per column
        for (std::size_t ii = i * sub; ii < (i + 1) * sub; ++ii) {
          total += solid;
          for (std::size_t c = 0; c < fine.names.size(); ++c) {
            out.values[c][j * width + i] += solid * fine.values[c][jj * fw + ii];
            out.errors[c][j * width + i] += solid * fine.errors[c][jj * fw + ii];
          }
        }
      }
      for (std::size_t c = 0; c < fine.names.size(); ++c) {
        out.values[c][j * width + i] /= total;
        out.errors[c][j * width + i] /= total;
      }
    }
  return out;
}

}  // namespace sss
