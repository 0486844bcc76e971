// Penner's pre-integrated skin table (Penner & Borshukov, "Pre-Integrated Skin Shading",
// GPU Pro 2, 2011) for a sphere under a distant light (issue #11): B/E0 per RGB channel
// against N·L (columns) and the curvature 1/R0 (rows), for the exact sphere kernel, the
// paper's dipole on the sphere (both as `lit` computes them) or Penner's own ring integral
// of the planar dipole (lighting/penner.h), all the same quantity: exitance per unit
// irradiance on a plane facing the light, dimensionless.
//
// Axes, at cell centres (as a GPU samples a texture at texel centres):
//   column i: N·L = −1 + (2i + 1)/W,                     u = N·L/2 + 1/2
//   row j:    1/R0 = c_min + (j + ½)(c_max − c_min)/H,   v = (1/R0 − c_min)/(c_max − c_min)
// with c_min = 1/max_radius, c_max = 1/min_radius: row 0 is the flattest (largest radius),
// the first row in memory and the top row of an image file, which is v ≈ 0 in both GL and
// Direct3D.
#pragma once

#include <atomic>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "medium.h"

namespace sss {

class SeriesSummer;

// best: the exact kernel of the named best sphere model (sphere_model.h, beam/robin),
// lit's exact column under `lit --source beam --boundary robin`.
enum class LutModel { exact, dipole, penner, best };

const char* lut_model_name(LutModel model);
std::optional<LutModel> parse_lut_model(const std::string& name);
const char* lut_model_names();  // "exact, dipole, penner, best", for messages

// What a value of the table is, in words (for the help, the CSV and the JSON).
std::string lut_normalisation(LutModel model);

struct LutSpec {
  LutModel model = LutModel::exact;
  std::size_t width = 128, height = 64;  // each in [kMinSize, kMaxSize]
  double min_radius_mm = 2, max_radius_mm = 200;
  double tolerance = 1e-7;  // as lit's (LitOptions::tolerance); penner's alike
  const std::atomic<bool>* cancel = nullptr;

  static constexpr std::size_t kMinSize = 2, kMaxSize = 4096;
};

struct PreintegratedLut {
  LutSpec spec;
  std::vector<Medium> channels;          // R, G, B (one η)
  std::vector<MediumQuantities> quantities;
  std::vector<double> n_dot_l;           // W, cell centres, increasing
  std::vector<double> angle_deg;         // γ = acos(N·L), degrees, as given to lit_profiles
  std::vector<double> curvature_per_mm;  // H, cell centres, increasing (row 0 the flattest)
  std::vector<double> radius_mm;         // 1/curvature: the radius each row is computed at
  std::vector<double> value;             // B/E0 at [(row·W + column)·channels + channel]
  // exact: lit's exact_error; penner: the quadrature's estimate; dipole: not estimated (0).
  std::vector<double> error;
  // exact, best: cells where the value does not exceed its error estimate, written as 0
  // (the dark side of large spheres; for best the beam series' 1e-5 of the peak)
  std::size_t below_error = 0;
  std::string summed_on;        // exact and dipole: where lit's series was summed

  double at(std::size_t row, std::size_t column, std::size_t channel) const {
    return value[(row * spec.width + column) * channels.size() + channel];
  }
  double max_value() const;
  double max_error() const;  // the largest error estimate, 0 for dipole
};

// Throws ParameterError naming the first bad option: the media (validate), one η for all,
// width and height in [2, 4096], max-radius ≤ 1e4 mm, min-radius ≥ 1.01 z0 of every
// channel, min-radius < max-radius, tolerance in [1e-12, 1e-3].
void validate_lut(const std::vector<Medium>& channels, const LutSpec& spec);

// The axes alone (validated as above), the values empty.
PreintegratedLut lut_axes(const std::vector<Medium>& channels, const LutSpec& spec);

// The table: exact and dipole with one lit_profiles call per row (every angle at once, its
// series summed on `summer`, the CPU when null), penner with penner_profile per row and
// channel, rows shared among the hardware threads.
PreintegratedLut preintegrated_lut(const std::vector<Medium>& channels, const LutSpec& spec,
                                   SeriesSummer* summer = nullptr);

}  // namespace sss
