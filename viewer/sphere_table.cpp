#include "sphere_table.h"

#include <algorithm>
#include <cmath>

#include "lighting/environment_response.h"
#include "lighting/spherical_harmonics.h"
#include "parameter_error.h"

namespace sss {
namespace {

void require_finite_radius(double radius_mm) {
  if (!(radius_mm < INFINITY))
    throw ParameterError("radius", radius_mm, "finite, for a rendered sphere", "mm");
}

double luminance(const std::vector<float>& rgb3, std::size_t i) {
  return 0.2126 * rgb3[3 * i] + 0.7152 * rgb3[3 * i + 1] + 0.0722 * rgb3[3 * i + 2];
}

}  // namespace

std::size_t table_samples_for(double radius_px) {
  return std::clamp<std::size_t>(static_cast<std::size_t>(2 * radius_px) + 64, 128, 8192);
}

std::size_t zoomable_table_samples(const std::vector<Medium>& rgb, double radius_mm,
                                   double radius_px, double theta_max_rad) {
  // The pixel rule covers [0, π/2]; the same t spacing over a longer range needs
  // sqrt(θ_max/(π/2)) times the samples.
  const double span = std::sqrt(theta_max_rad / (0.5 * M_PI));
  double needed = span * static_cast<double>(table_samples_for(radius_px));
  for (const Medium& m : rgb)
    needed = std::max(needed, 1 + 25 * std::sqrt(theta_max_rad * radius_mm / derive(m).z0_mm));
  return static_cast<std::size_t>(std::clamp(std::ceil(needed), 128.0, 8192.0));
}

SphereTable make_sphere_table(const std::vector<Medium>& rgb, double radius_mm,
                              std::size_t samples, const ProfileOptions& options,
                              SeriesSummer* summer, double theta_max_rad) {
  require_finite_radius(radius_mm);
  if (!(theta_max_rad > 0 && theta_max_rad <= M_PI))
    throw ParameterError("theta_max", theta_max_rad, "(0, pi]", "rad");
  SphereTable table;
  table.samples = std::max<std::size_t>(samples, 2);
  table.theta_max_rad = theta_max_rad;
  std::vector<double> distances(table.samples);
  for (std::size_t i = 0; i < table.samples; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(table.samples - 1);
    distances[i] = radius_mm * theta_max_rad * t * t;
  }
  // The geodesic distance may not pass the antipode, π R0 as validated.
  if (theta_max_rad == M_PI) distances.back() = max_distance_mm(radius_mm);
  // The beam's profile (and single scattering) diverges where the ray enters and leaves,
  // s = 0 and s = π R0 (the core refuses both): the entry point's sample takes the value of the first positive
  // one, R0 θ_max/(N−1)², so the shader's lookup stays finite and the peak below is that
  // sample's; the antipode's, on a table over [0, π], that of the sample before it.
  if (diverges_at_ends(options.model)) {
    distances[0] = distances[1];
    if (theta_max_rad == M_PI) distances.back() = distances[table.samples - 2];
  }
  const std::vector<Profile> profiles = sphere_profiles(rgb, radius_mm, distances, options, summer);
  table.exact_rgb.resize(3 * table.samples);
  table.dipole_rgb.resize(3 * table.samples);
  for (std::size_t ch = 0; ch < profiles.size() && ch < 3; ++ch) {
    const Profile& p = profiles[ch];
    const double albedo = p.quantities.albedo;  // Jensen's R_d = α' R for colours
    table.terms = std::max(table.terms, p.terms);
    table.summed_on = p.summed_on;
    for (std::size_t i = 0; i < table.samples; ++i) {
      const bool resolved = p.significant(i);
      table.below_error += !resolved;
      table.exact_rgb[3 * i + ch] = resolved ? static_cast<float>(albedo * p.exact[i]) : 0.0f;
      table.dipole_rgb[3 * i + ch] = static_cast<float>(albedo * p.dipole[i]);
    }
  }
  table.peak_luminance = std::max(luminance(table.exact_rgb, 0), luminance(table.dipole_rgb, 0));
  return table;
}

double glow_half_angle_rad(const SphereTable& table, double fraction_of_peak) {
  const double floor = fraction_of_peak * table.peak_luminance;
  std::size_t last = 0;
  for (std::size_t i = 0; i < table.samples; ++i)
    if (luminance(table.exact_rgb, i) >= floor || luminance(table.dipole_rgb, i) >= floor) last = i;
  const double t = static_cast<double>(last) / static_cast<double>(std::max<std::size_t>(table.samples - 1, 1));
  return table.theta_max_rad * t * t;
}

LitTable make_lit_table(const std::vector<LitProfile>& channels) {
  LitTable table;
  if (channels.empty()) return table;
  table.angle_deg = channels[0].angle_deg;
  const std::size_t n = table.samples();
  table.exact_rgb.resize(3 * n);
  table.dipole_rgb.resize(3 * n);
  for (int ch = 0; ch < 3; ++ch) {
    const LitProfile& p = channels[channels.size() == 3 ? ch : 0];
    table.terms = std::max(table.terms, p.terms);
    for (std::size_t i = 0; i < n; ++i) {
      // As on the pencil table: an exact value not above its error bound is drawn black.
      const bool resolved = p.significant(i);
      if (channels.size() == 3 || ch == 0) table.below_error += !resolved;
      table.exact_rgb[3 * i + ch] = resolved ? static_cast<float>(p.exact[i]) : 0.0f;
      table.dipole_rgb[3 * i + ch] = static_cast<float>(p.dipole[i]);
    }
  }
  for (std::size_t i = 0; i < n; ++i)
    table.peak_luminance = std::max({table.peak_luminance, luminance(table.exact_rgb, i),
                                     luminance(table.dipole_rgb, i)});
  return table;
}

LitTable make_lit_table(const std::vector<Medium>& rgb, double radius_mm,
                        const LitOptions& options, SeriesSummer* summer) {
  require_finite_radius(radius_mm);
  return make_lit_table(
      lit_profiles(rgb, radius_mm, lit_table_angles_deg(rgb, radius_mm), options, summer));
}

EnvironmentShading make_environment_shading(const std::vector<Medium>& rgb, double radius_mm,
                                            const Environment& env, const LitOptions& options,
                                            SeriesSummer* summer,
                                            const std::optional<RendererColumn>& right,
                                            double renderer_tolerance) {
  require_finite_radius(radius_mm);
  EnvironmentShading s;
  s.lmax = env.lmax;
  s.suns = env.suns;
  s.description = env.description;
  LitColumnOptions lo;
  lo.tolerance = renderer_tolerance;
  lo.cancel = options.cancel;
  // The right half's column at `angles` for channel c: the dipole's, or the renderer model's.
  auto right_column = [&](const LitProfile& q, std::size_t c, const std::vector<double>& angles) {
    if (!right) return q.dipole;
    return renderer_lit_columns(rgb[c], radius_mm, angles, {*right}, lo)[0].values;
  };
  if (!env.suns.empty()) {
    const std::vector<LitProfile> p =
        lit_profiles(rgb, radius_mm, lit_table_angles_deg(rgb, radius_mm), options, summer);
    s.lit = make_lit_table(p);
    if (right) {
      s.lit.peak_luminance = 0;
      for (std::size_t c = 0; c < 3; ++c) {
        const std::vector<double> v = right_column(p[p.size() == 3 ? c : 0], c, s.lit.angle_deg);
        for (std::size_t i = 0; i < v.size(); ++i) s.lit.dipole_rgb[3 * i + c] = static_cast<float>(v[i]);
      }
    }
  }
  // β_l of the six columns (exact r, g, b, dipole r, g, b) in one projection.
  const ZonalColumnsFn columns = [&](const std::vector<double>& angles) {
    const std::vector<LitProfile> p = lit_profiles(rgb, radius_mm, angles, options, summer);
    ZonalColumns z;
    for (int row = 0; row < 2; ++row)
      for (std::size_t c = 0; c < 3; ++c) {
        const LitProfile& q = p[p.size() == 3 ? c : 0];
        z.names.push_back(row == 0 ? "exact" : "right");
        z.values.push_back(row == 0 ? q.exact : right_column(q, c, angles));
        z.errors.push_back(std::vector<double>(angles.size(), 0.0));
      }
    return z;
  };
  bool smooth = false;
  for (const Rgb& v : env.radiance_sh) smooth |= v[0] != 0 || v[1] != 0 || v[2] != 0;
  for (int row = 0; row < 2; ++row) s.sh_rgb[row].assign(3 * sh_count(env.lmax), 0.0f);
  for (const Rgb& v : env.radiance_sh)
    for (int c = 0; c < 3; ++c) s.radiance_rgb.push_back(static_cast<float>(v[c]));
  if (smooth) {
    const ZonalCoefficients z = zonal_coefficients(columns, env.lmax);
    for (int l = 0; l <= env.lmax; ++l)
      for (int m = -l; m <= l; ++m)
        for (int row = 0; row < 2; ++row)
          for (int c = 0; c < 3; ++c)
            s.sh_rgb[row][3 * sh_index(l, m) + c] =
                static_cast<float>(z.beta[3 * row + c][l] * env.radiance_sh[sh_index(l, m)][c]);
  }
  s.diffuse_lmax = env.lmax;
  for (int j = 0; j < 32; ++j)
    for (int i = 0; i < 64; ++i) {
      const double theta = (j + 0.5) * M_PI / 32, phi = -M_PI + (i + 0.5) * 2 * M_PI / 64;
      for (int row = 0; row < 2; ++row) {
        const Rgb v = shade_environment(s, row, std::sin(theta) * std::cos(phi),
                                        std::sin(theta) * std::sin(phi), std::cos(theta));
        s.peak_luminance =
            std::max(s.peak_luminance, 0.2126 * v[0] + 0.7152 * v[1] + 0.0722 * v[2]);
      }
    }
  // The bands' rms response, from the top down: cut where what is left is invisible.
  double rest = 0;
  for (int l = env.lmax; l > 0; --l) {
    double band = 0;
    for (int row = 0; row < 2; ++row)
      for (int c = 0; c < 3; ++c) {
        double power = 0;
        for (int m = -l; m <= l; ++m) power += std::pow(s.sh_rgb[row][3 * sh_index(l, m) + c], 2);
        band = std::max(band, std::sqrt(power / (4 * M_PI)));
      }
    rest += band;
    if (rest > 1e-4 * s.peak_luminance) break;
    s.diffuse_lmax = l - 1;
  }
  return s;
}

Rgb shade_environment(const EnvironmentShading& s, int row, double x, double y, double z) {
  Rgb out{};
  std::vector<double> basis;
  real_sh(s.diffuse_lmax, x, y, z, basis);
  for (std::size_t k = 0; k < basis.size(); ++k)
    for (int c = 0; c < 3; ++c) out[c] += s.sh_rgb[row][3 * k + c] * basis[k];
  const std::vector<float>& table = row == 0 ? s.lit.exact_rgb : s.lit.dipole_rgb;
  for (const EnvironmentSun& sun : s.suns) {
    const double st = std::sin(sun.theta_deg * M_PI / 180), ct = std::cos(sun.theta_deg * M_PI / 180);
    const double sx = st * std::cos(sun.phi_deg * M_PI / 180), sy = st * std::sin(sun.phi_deg * M_PI / 180);
    const double gamma = std::acos(std::clamp(x * sx + y * sy + z * ct, -1.0, 1.0)) * 180 / M_PI;
    // Linear interpolation in γ between the table's angles, as the shader does.
    const std::vector<double>& a = s.lit.angle_deg;
    const std::size_t hi = std::min<std::size_t>(
        a.size() - 1, std::max<std::size_t>(1, std::upper_bound(a.begin(), a.end(), gamma) - a.begin()));
    const double f = std::clamp((gamma - a[hi - 1]) / (a[hi] - a[hi - 1]), 0.0, 1.0);
    for (int c = 0; c < 3; ++c)
      out[c] += sun.irradiance[c] * ((1 - f) * table[3 * (hi - 1) + c] + f * table[3 * hi + c]);
  }
  return out;
}

}  // namespace sss
