#include "lighting/environment.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "lighting/spherical_harmonics.h"
#include "numerics/quadrature.h"
#include "parameter_error.h"

namespace sss {
namespace {

constexpr double kDegree = M_PI / 180;

// RH01 Table 1, as printed: L00, L1−1, L10, L11, L2−2, L2−1, L20, L21, L22 (RGB).
struct Rh01Entry {
  const char* key;
  const char* name;
  double c[9][3];
};
const Rh01Entry kRh01[] = {
    {"grace", "Grace Cathedral",
     {{.79, .44, .54}, {.39, .35, .60}, {-.34, -.18, -.27}, {-.29, -.06, .01}, {-.11, -.05, -.12},
      {-.26, -.22, -.47}, {-.16, -.09, -.15}, {.56, .21, .14}, {.21, -.05, -.30}}},
    {"eucalyptus", "Eucalyptus Grove",
     {{.38, .43, .45}, {.29, .36, .41}, {.04, .03, .01}, {-.10, -.10, -.09}, {-.06, -.06, -.04},
      {.01, -.01, -.05}, {-.09, -.13, -.15}, {-.06, -.05, -.04}, {.02, -.00, -.05}}},
    {"stpeters", "St. Peter's Basilica",
     {{.36, .26, .23}, {.18, .14, .13}, {-.02, -.01, -.00}, {.03, .02, .01}, {.02, .01, .00},
      {-.05, -.03, -.01}, {-.09, -.08, -.07}, {.01, .00, .00}, {-.08, -.03, .00}}},
};

[[noreturn]] void bad(const std::string& spec, const std::string& why) {
  throw EnvironmentError("--env " + spec + ": " + why);
}

// "T,P" as two finite numbers, T in [0, max_theta], P in [−360, 360].
void parse_angles(const std::string& spec, const std::string& text, double max_theta,
                  double& theta, double& phi) {
  const std::size_t comma = text.find(',');
  if (comma == std::string::npos) bad(spec, "expected THETA,PHI in degrees after the ':'");
  auto number = [&](const std::string& part, const char* what) {
    char* end = nullptr;
    const double v = std::strtod(part.c_str(), &end);
    if (part.empty() || *end != '\0' || !std::isfinite(v))
      bad(spec, std::string(what) + " '" + part + "' is not a number");
    return v;
  };
  theta = number(text.substr(0, comma), "THETA");
  phi = number(text.substr(comma + 1), "PHI");
  if (theta < 0 || theta > max_theta)
    bad(spec, "THETA = " + format_number(theta) + " deg is outside the valid range [0, " +
                  format_number(max_theta) + "] deg");
  if (phi < -360 || phi > 360)
    bad(spec, "PHI = " + format_number(phi) + " deg is outside the valid range [-360, 360] deg");
}

Environment uniform_environment() {
  Environment e;
  e.description = "uniform: radiance 1 sr^-1 from every direction";
  e.lmax = 0;
  const double l00 = std::sqrt(4 * M_PI);
  e.radiance_sh = {{l00, l00, l00}};
  return e;
}

// The sky's gradient k c (1 + 2 cos θ)/3 above the horizon, zonal: L_l0 = 2π ∫₀¹ L(μ) Y_l0 dμ
// by Gauss–Legendre (the integrand is a polynomial in μ on [0, 1]: exact for l ≤ 60).
void add_sky(Environment& e, int lmax) {
  const double k = 1.8 / (7 * M_PI);
  const Rgb colour = {0.55, 0.75, 1.0};
  e.lmax = lmax;
  e.radiance_sh.assign(sh_count(lmax), Rgb{});
  const QuadratureRule& g = gauss_legendre(32);
  std::vector<double> y;
  for (std::size_t i = 0; i < g.node.size(); ++i) {
    const double mu = 0.5 * (g.node[i] + 1), w = 0.5 * g.weight[i];
    real_sh(lmax, std::sqrt(std::max(0.0, 1 - mu * mu)), 0, mu, y);
    const double radiance = k * (1 + 2 * mu) / 3;
    for (int l = 0; l <= lmax; ++l)
      for (int c = 0; c < 3; ++c)
        e.radiance_sh[sh_index(l, 0)][c] += 2 * M_PI * w * radiance * colour[c] * y[sh_index(l, 0)];
  }
  // The horizon's step makes L_l0 fall like l^{-3/2}: the rest beyond lmax, by Parseval
  // against the sky's total ∫ L² dω (exact: a polynomial).
  double total = 0, kept = 0;
  for (std::size_t i = 0; i < g.node.size(); ++i) {
    const double mu = 0.5 * (g.node[i] + 1), w = 0.5 * g.weight[i];
    const double radiance = k * (1 + 2 * mu) / 3;
    total += 2 * M_PI * w * radiance * radiance;
  }
  for (int c = 0; c < 3; ++c) {
    kept = 0;
    for (int l = 0; l <= lmax; ++l) kept += std::pow(e.radiance_sh[sh_index(l, 0)][c], 2);
    const double rest = std::max(0.0, total * colour[c] * colour[c] - kept);
    e.truncation_rms[c] = std::sqrt(rest / (4 * M_PI));
  }
}

}  // namespace

bool is_builtin_environment(const std::string& spec) {
  return spec == "uniform" || spec.rfind("sun:", 0) == 0 || spec.rfind("rh01:", 0) == 0 ||
         spec.rfind("sky:", 0) == 0;
}

const char* environment_spec_help() {
  return "uniform, sun:THETA,PHI, rh01:grace|eucalyptus|stpeters, sky:THETA,PHI, or an "
         "equirectangular .hdr or .exr file";
}

Environment parse_environment_spec(const std::string& spec) {
  if (spec == "uniform") return uniform_environment();
  if (spec.rfind("sun:", 0) == 0) {
    Environment e;
    EnvironmentSun sun;
    parse_angles(spec, spec.substr(4), 180, sun.theta_deg, sun.phi_deg);
    sun.irradiance = {1, 1, 1};
    e.suns.push_back(sun);
    e.lmax = 0;
    e.radiance_sh = {Rgb{}};
    e.description = "sun: a distant light of irradiance 1 from theta=" +
                    format_number(sun.theta_deg) + " deg, phi=" + format_number(sun.phi_deg) +
                    " deg";
    return e;
  }
  if (spec.rfind("rh01:", 0) == 0) {
    const std::string key = spec.substr(5);
    for (const Rh01Entry& r : kRh01) {
      if (key != r.key) continue;
      Environment e;
      e.lmax = 2;
      e.radiance_sh.assign(9, Rgb{});
      for (int i = 0; i < 9; ++i)
        for (int c = 0; c < 3; ++c) e.radiance_sh[i][c] = r.c[i][c];
      e.description = std::string("rh01: ") + r.name +
                      ", the nine radiance coefficients of Ramamoorthi & Hanrahan 2001, "
                      "Table 1, in their basis and axes";
      return e;
    }
    bad(spec, "'" + key + "' is not one of grace, eucalyptus, stpeters");
  }
  if (spec.rfind("sky:", 0) == 0) {
    Environment e;
    EnvironmentSun sun;
    parse_angles(spec, spec.substr(4), 89.999, sun.theta_deg, sun.phi_deg);
    sun.irradiance = {1, 1, 1};
    add_sky(e, 24);
    e.suns.push_back(sun);
    e.description = "sky: a sun of irradiance 1 at theta=" + format_number(sun.theta_deg) +
                    " deg, phi=" + format_number(sun.phi_deg) +
                    " deg over a sky k c (1 + 2 cos theta)/3 (k = 1.8/(7 pi), c = 0.55, 0.75, "
                    "1), 0 below the horizon";
    return e;
  }
  bad(spec, std::string("not a built-in environment (") + environment_spec_help() + ")");
}

Environment image_environment(const LatLongImage& image, const std::string& description,
                              int lmax, double sun_threshold, std::size_t max_suns) {
  const std::size_t w = image.width, h = image.height;
  if (w == 0 || h == 0 || image.rgb.size() != 3 * w * h)
    throw EnvironmentError("--env " + description + ": the image is empty");
  if (lmax < 0 || lmax > 64)
    throw EnvironmentError("--env " + description + ": order " + std::to_string(lmax) +
                           " is outside the valid range [0, 64]");
  for (std::size_t k = 0; k < image.rgb.size(); ++k)
    if (!std::isfinite(image.rgb[k]) || image.rgb[k] < 0)
      throw EnvironmentError("--env " + description + ": pixel (" + std::to_string(k / 3 % w) +
                             ", " + std::to_string(k / 3 / w) + ") has radiance " +
                             format_number(image.rgb[k]) + "; valid: finite and >= 0");
  // Pixel solid angles and directions.
  std::vector<double> solid(h), cos_t(h), sin_t(h);
  for (std::size_t j = 0; j < h; ++j) {
    const double t0 = M_PI * j / h, t1 = M_PI * (j + 1) / h, t = 0.5 * (t0 + t1);
    solid[j] = (2 * M_PI / w) * (std::cos(t0) - std::cos(t1));
    cos_t[j] = std::cos(t);
    sin_t[j] = std::sin(t);
  }
  auto luminance = [&](std::size_t p) {
    return 0.2126 * image.rgb[3 * p] + 0.7152 * image.rgb[3 * p + 1] + 0.0722 * image.rgb[3 * p + 2];
  };
  double mean = 0;
  for (std::size_t j = 0; j < h; ++j)
    for (std::size_t i = 0; i < w; ++i) mean += luminance(j * w + i) * solid[j];
  mean /= 4 * M_PI;
  // The sharp part: 4-connected groups above the threshold (wrapping in φ).
  std::vector<int> group(w * h, -1);
  std::vector<std::vector<std::size_t>> groups;
  const double cut = sun_threshold * mean;
  for (std::size_t p = 0; p < w * h; ++p) {
    if (group[p] >= 0 || !(mean > 0) || luminance(p) <= cut) continue;
    std::vector<std::size_t> stack = {p}, members;
    group[p] = static_cast<int>(groups.size());
    while (!stack.empty()) {
      const std::size_t q = stack.back();
      stack.pop_back();
      members.push_back(q);
      const std::size_t qi = q % w, qj = q / w;
      const std::size_t next[4] = {qj * w + (qi + 1) % w, qj * w + (qi + w - 1) % w,
                                   qj + 1 < h ? q + w : q, qj > 0 ? q - w : q};
      for (std::size_t n : next)
        if (group[n] < 0 && luminance(n) > cut) {
          group[n] = group[p];
          stack.push_back(n);
        }
    }
    groups.push_back(std::move(members));
  }
  std::vector<std::pair<double, std::size_t>> power;  // (power, group)
  for (std::size_t g = 0; g < groups.size(); ++g) {
    double s = 0;
    for (std::size_t q : groups[g]) s += luminance(q) * solid[q / w];
    power.push_back({s, g});
  }
  std::sort(power.rbegin(), power.rend());
  std::vector<char> sharp(w * h, 0);
  Environment e;
  for (std::size_t k = 0; k < std::min(max_suns, power.size()); ++k) {
    double d[3] = {0, 0, 0};
    EnvironmentSun sun;
    for (std::size_t q : groups[power[k].second]) {
      const std::size_t i = q % w, j = q / w;
      const double phi = -M_PI + (i + 0.5) * 2 * M_PI / w, weight = luminance(q) * solid[j];
      d[0] += weight * sin_t[j] * std::cos(phi);
      d[1] += weight * sin_t[j] * std::sin(phi);
      d[2] += weight * cos_t[j];
      for (int c = 0; c < 3; ++c) sun.irradiance[c] += image.rgb[3 * q + c] * solid[j];
      sharp[q] = 1;
    }
    const double n = std::sqrt(d[0] * d[0] + d[1] * d[1] + d[2] * d[2]);
    sun.theta_deg = std::acos(std::clamp(d[2] / n, -1.0, 1.0)) / kDegree;
    sun.phi_deg = std::atan2(d[1], d[0]) / kDegree;
    e.suns.push_back(sun);
  }
  // The smooth part: the rest, projected pixel by pixel.
  e.lmax = lmax;
  e.radiance_sh.assign(sh_count(lmax), Rgb{});
  Rgb total{};
  std::vector<double> y;
  for (std::size_t j = 0; j < h; ++j)
    for (std::size_t i = 0; i < w; ++i) {
      const std::size_t q = j * w + i;
      if (sharp[q]) continue;
      const double phi = -M_PI + (i + 0.5) * 2 * M_PI / w;
      real_sh(lmax, sin_t[j] * std::cos(phi), sin_t[j] * std::sin(phi), cos_t[j], y);
      for (int c = 0; c < 3; ++c) {
        const double v = image.rgb[3 * q + c] * solid[j];
        total[c] += v * image.rgb[3 * q + c];
        for (std::size_t k = 0; k < y.size(); ++k) e.radiance_sh[k][c] += v * y[k];
      }
    }
  for (int c = 0; c < 3; ++c) {
    double kept = 0;
    for (const Rgb& v : e.radiance_sh) kept += v[c] * v[c];
    e.truncation_rms[c] = std::sqrt(std::max(0.0, total[c] - kept) / (4 * M_PI));
  }
  e.description = description + " (" + std::to_string(w) + "x" + std::to_string(h) +
                  " pixels; " + std::to_string(e.suns.size()) + " sharp part" +
                  (e.suns.size() == 1 ? "" : "s") + " above " + format_number(sun_threshold) +
                  "x the mean luminance as suns, the rest to order " + std::to_string(lmax) + ")";
  return e;
}

void rotate_environment(Environment& env, double degrees) {
  for (int c = 0; c < 3; ++c) {
    rotate_sh_about_z(env.lmax, degrees * kDegree, &env.radiance_sh[0][c], 3);
  }
  for (EnvironmentSun& s : env.suns) {
    s.phi_deg = std::remainder(s.phi_deg + degrees, 360.0);
  }
}

Rgb environment_radiance(const Environment& env, double x, double y, double z) {
  std::vector<double> basis;
  real_sh(env.lmax, x, y, z, basis);
  Rgb out{};
  for (std::size_t k = 0; k < basis.size(); ++k)
    for (int c = 0; c < 3; ++c) out[c] += env.radiance_sh[k][c] * basis[k];
  return out;
}

}  // namespace sss
