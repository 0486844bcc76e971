// Distant environments (issue #22): radiance arriving from every direction, split into a
// sharp part, distant suns handled exactly as `lit`'s distant light, and a smooth part in
// real spherical harmonics (lighting/spherical_harmonics.h), per RGB channel.
//
// Directions: +z up, (x, y, z) = (sin θ cos φ, sin θ sin φ, cos θ), θ the polar angle from
// +z and φ the azimuth from +x towards +y. A latitude-longitude image of W × H pixels has
// its pixel centres at θ = (j + ½) 180°/H (row 0 at the top, +z) and
// φ = −180° + (i + ½) 360°/W (column 0 at −x, the image's centre facing +x).
//
// Built-ins (parse_environment_spec):
//   uniform        radiance 1 sr⁻¹ from every direction (L_00 = √(4π))
//   sun:T,P        a distant light of irradiance 1 (on a plane facing it) from θ = T, φ = P
//                  degrees
//   rh01:NAME      the nine coefficients of RH01's Table 1, in its basis and axes (taken as
//                  ours): grace (Grace Cathedral), eucalyptus (Eucalyptus Grove), stpeters
//                  (St. Peter's Basilica), as printed (two decimals)
//   sky:T,P        a sun of irradiance 1 at θ = T, φ = P (T < 90) over a sky of radiance
//                  L(θ) = k c (1 + 2 cos θ)/3 above the horizon (the CIE overcast sky's
//                  gradient) and 0 below, k = 1.8/(7π) so that the sky gives a horizontal
//                  plane irradiance 0.2, c = (0.55, 0.75, 1) per RGB channel (bluish)
#pragma once

#include <array>
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace sss {

using Rgb = std::array<double, 3>;

struct EnvironmentSun {
  double theta_deg = 0, phi_deg = 0;
  Rgb irradiance{};  // on a plane facing the sun
};

struct Environment {
  std::string description;           // for the '#' lines: what it is, as given
  int lmax = 0;                      // the smooth part's highest order
  std::vector<Rgb> radiance_sh;      // L_lm at sh_index(l, m), sr⁻¹, per channel
  std::vector<EnvironmentSun> suns;  // the sharp part
  // An estimate of the smooth part's truncation: the radiance of the orders above lmax,
  // root-mean-square over the sphere (0 for the built-ins that are exact at lmax).
  Rgb truncation_rms{};
};

// A spec or image that is not valid: the message names the spec, the bad part and what
// is valid.
class EnvironmentError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// Throws EnvironmentError; a spec that is not a built-in is taken as a file name by the
// caller (viewer/).
Environment parse_environment_spec(const std::string& spec);
// Whether `spec` names a built-in (uniform, sun:, rh01:, sky:), valid or not.
bool is_builtin_environment(const std::string& spec);
const char* environment_spec_help();  // "uniform, sun:THETA,PHI, rh01:grace|..., sky:..."

// A latitude-longitude image of radiance (linear, sr⁻¹), RGB interleaved, row 0 at +z.
struct LatLongImage {
  std::size_t width = 0, height = 0;
  std::vector<float> rgb;
};

// The smooth part to `lmax` by quadrature over the pixels (each pixel's solid angle
// (2π/W)(cos θ_top − cos θ_bottom)); the sharp part: the connected groups of pixels brighter
// than `sun_threshold` times the image's mean luminance, the `max_suns` brightest by power,
// each one sun at its power-weighted mean direction with the group's total irradiance.
// truncation_rms from the power of the image not captured to lmax (Parseval).
// Throws EnvironmentError for an empty image, non-finite or negative pixels (naming the
// first), lmax outside [0, 64].
Environment image_environment(const LatLongImage& image, const std::string& description,
                              int lmax = 24, double sun_threshold = 50,
                              std::size_t max_suns = 8);

// Rotates the environment about +z by `degrees` (what came from azimuth φ comes from
// φ + degrees).
void rotate_environment(Environment& env, double degrees);

// Its radiance at a direction (smooth part only), for tests and previews.
Rgb environment_radiance(const Environment& env, double x, double y, double z);

}  // namespace sss
