#include "lighting/band_factors.h"

#include <algorithm>
#include <cmath>

#include "lighting/distant_light.h"
#include "lighting/environment_response.h"
#include "parameter_error.h"

namespace sss {
namespace {

// β_l of every channel's column for one radius: the channels are the columns.
ZonalCoefficients channel_bands(const std::vector<Medium>& channels, double radius_mm,
                                const LitOptions& options, bool dipole, int order) {
  const ZonalColumnsFn fn = [&](const std::vector<double>& angles) {
    const std::vector<LitProfile> p = lit_profiles(channels, radius_mm, angles, options);
    ZonalColumns z;
    for (std::size_t c = 0; c < p.size(); ++c) {
      z.names.push_back(std::string(1, "rgb"[c % 3]));
      z.values.push_back(dipole ? p[c].dipole : p[c].exact);
      z.errors.push_back(dipole ? std::vector<double>(angles.size(), 0.0) : p[c].exact_error);
    }
    return z;
  };
  return zonal_coefficients(fn, order);
}

}  // namespace

double lambert_band(int l) {
  if (l == 0) return M_PI;
  if (l == 1) return 2 * M_PI / 3;
  if (l % 2) return 0;
  // l! / (2^l ((l/2)!)²) = C(l, l/2)/2^l, by lgamma to stay finite at l = 64.
  const double ratio = std::exp(std::lgamma(l + 1.0) - 2 * std::lgamma(l / 2 + 1.0) - l * std::log(2.0));
  return 2 * M_PI * ((l / 2) % 2 ? 1 : -1) * ratio / ((l + 2.0) * (l - 1.0));
}

BandRatios band_ratios(const std::vector<Medium>& channels, double radius_mm,
                       const LitOptions& options, int order) {
  const ZonalCoefficients flat = channel_bands(channels, INFINITY, options, false, order);
  const ZonalCoefficients exact = channel_bands(channels, radius_mm, options, false, order);
  const ZonalCoefficients dipole = channel_bands(channels, radius_mm, options, true, order);
  BandRatios r;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    r.exact.emplace_back();
    r.dipole.emplace_back();
    for (int l = 0; l <= order; ++l) {
      const double b = flat.beta[c][l];
      const bool ill = std::fabs(b) < 1e-3 * flat.beta[c][0];
      r.exact.back().push_back(ill ? NAN : exact.beta[c][l] / b);
      r.dipole.back().push_back(ill ? NAN : dipole.beta[c][l] / b);
    }
  }
  return r;
}

BandFactors band_factors(const std::vector<Medium>& channels, const BandFactorSpec& spec) {
  if (spec.model == LutModel::penner)
    throw ParameterError("model", 0, "exact, best or dipole with --sh (penner is not zonal)", "");
  if (spec.order < 0 || spec.order > 64) throw ParameterError("sh", spec.order, "[0, 64]", "");
  LutSpec check;  // the rows and media as the N.L table validates them
  check.width = 2;
  check.height = spec.height;
  check.min_radius_mm = spec.min_radius_mm;
  check.max_radius_mm = spec.max_radius_mm;
  check.tolerance = spec.tolerance;
  const PreintegratedLut axes = lut_axes(channels, check);
  BandFactors out;
  out.spec = spec;
  out.channels = channels;
  out.curvature_per_mm = axes.curvature_per_mm;
  out.radius_mm = axes.radius_mm;
  LitOptions options;
  options.tolerance = spec.tolerance;
  options.cancel = spec.cancel;
  if (spec.model == LutModel::best) options.model = preset_model(ModelPreset::best);
  const bool dipole = spec.model == LutModel::dipole;
  const int L = spec.order;
  const std::size_t nc = channels.size();
  // The flat surface: lit at R0 = ∞ (every column `local`, or the model's own flat surface).
  const ZonalCoefficients flat = channel_bands(channels, INFINITY, options, false, L);
  for (int l = 0; l <= L; ++l)
    for (std::size_t c = 0; c < nc; ++c) {
      out.flat_beta.push_back(flat.beta[c][l]);
      out.ill_conditioned.push_back(std::fabs(flat.beta[c][l]) < 1e-3 * flat.beta[c][0]);
    }
  out.factor.assign(spec.height * (L + 1) * nc, 0.0);
  out.error = out.factor;
  for (std::size_t row = 0; row < spec.height; ++row) {
    const ZonalCoefficients z = channel_bands(channels, out.radius_mm[row], options, dipole, L);
    for (int l = 0; l <= L; ++l)
      for (std::size_t c = 0; c < nc; ++c) {
        if (out.ill_conditioned[l * nc + c]) continue;
        const std::size_t k = (row * (L + 1) + l) * nc + c;
        const double b = flat.beta[c][l];
        out.factor[k] = z.beta[c][l] / b;
        out.error[k] = (z.error[c][l] + std::fabs(out.factor[k]) * flat.error[c][l]) / std::fabs(b);
      }
  }
  // Lambert in closed form; wrap shading max(0, t + ½)/(3/2)² by the same projection.
  const ZonalColumnsFn wrap = [](const std::vector<double>& angles) {
    ZonalColumns z;
    z.names = {"wrap"};
    z.values.resize(1);
    for (double a : angles) {
      const double t = std::cos(a * M_PI / 180);
      z.values[0].push_back(std::max(0.0, t + 0.5) / 2.25);
    }
    z.errors = {std::vector<double>(angles.size(), 0.0)};
    return z;
  };
  const ZonalCoefficients w = zonal_coefficients(wrap, L);
  for (int l = 0; l <= L; ++l) {
    out.lambert_beta.push_back(lambert_band(l));
    out.wrap_beta.push_back(w.beta[0][l]);
  }
  return out;
}

}  // namespace sss
