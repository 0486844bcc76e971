#include "lighting/preintegrated_lut.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <exception>
#include <thread>

#include "lighting/distant_light.h"
#include "lighting/penner.h"
#include "parameter_error.h"
#include "sphere_series.h"

namespace sss {
namespace {

constexpr double kDegree = M_PI / 180;

std::string channel_name(std::size_t c, std::size_t channels) {
  return channels == 3 ? std::string(1, "rgb"[c]) : std::to_string(c);
}

void require_size(const char* name, std::size_t n) {
  if (n < LutSpec::kMinSize || n > LutSpec::kMaxSize)
    throw ParameterError(name, static_cast<double>(n),
                         "[" + std::to_string(LutSpec::kMinSize) + ", " +
                             std::to_string(LutSpec::kMaxSize) + "]",
                         "");
}

// Penner's rows, shared out in contiguous blocks among the hardware threads; the first
// exception of any block is rethrown after all have joined.
template <class Row>
void rows_on_threads(std::size_t rows, const Row& row, const std::atomic<bool>* cancel) {
  const std::size_t threads =
      std::min<std::size_t>(std::max(1u, std::thread::hardware_concurrency()), rows);
  std::vector<std::exception_ptr> failure(threads);
  auto block = [&](std::size_t t) {
    try {
      for (std::size_t j = t; j < rows; j += threads) {
        if (cancel && cancel->load(std::memory_order_relaxed)) throw Cancelled();
        row(j);
      }
    } catch (...) {
      failure[t] = std::current_exception();
    }
  };
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(block, t);
  block(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : failure)
    if (e) std::rethrow_exception(e);
}

}  // namespace

const char* lut_model_name(LutModel model) {
  switch (model) {
    case LutModel::exact: return "exact";
    case LutModel::dipole: return "dipole";
    case LutModel::penner: return "penner";
    case LutModel::best: return "best";
  }
  return "?";
}

std::optional<LutModel> parse_lut_model(const std::string& name) {
  for (LutModel m : {LutModel::exact, LutModel::dipole, LutModel::penner, LutModel::best})
    if (name == lut_model_name(m)) return m;
  return std::nullopt;
}

const char* lut_model_names() { return "exact, dipole, penner, best"; }

std::string lut_normalisation(LutModel model) {
  const std::string flat =
      " Flat limit (R0 -> inf): Ft(eta, N.L) max(N.L, 0) x alpha' (e^(-k z0) + "
      "e^(-k (z0 + 2 zb)))/2, lit's `local` column.";
  switch (model) {
    case LutModel::exact:
      return "B/E0 = alpha' R0^2 Int R_exact(theta) Ft(eta, mu_i) max(mu_i, 0) dOmega_i with the "
             "exact sphere kernel: lit's `exact` column at gamma = acos(N.L), the radius of "
             "the row." + flat;
    case LutModel::dipole:
      return "B/E0 = alpha' R0^2 Int R_dipole(theta) Ft(eta, mu_i) max(mu_i, 0) dOmega_i with "
             "the paper's dipole on the sphere (3-D distances): lit's `dipole` column at "
             "gamma = acos(N.L), the radius of the row." + flat;
    case LutModel::best:
      return "B/E0 = alpha' R0^2 Int R(theta) Ft(eta, mu_i) max(mu_i, 0) dOmega_i with the "
             "exact sphere kernel of the best model, beam/robin (sources along each refracted "
             "ray, the partial-current boundary on R0): lit's `exact` column with --source "
             "beam --boundary robin at gamma = acos(N.L), the radius of the row. Flat limit "
             "(R0 -> inf): Ft(eta, N.L) max(N.L, 0) x alpha' sigma_t'/((sigma_t' + k cos "
             "theta_t)(1 + k zb)), theta_t the refracted angle.";
    case LutModel::penner:
      return "Penner & Borshukov 2011's ring integral D(theta, r) = Int q(cos(theta + x)) "
             "R(2 r sin(|x|/2)) dx / Int R(2 r sin(|x|/2)) dx over x in [-pi, pi], "
             "theta = acos(N.L), r the radius of the row, q(mu) = mu Ft(eta, mu) for mu > 0 "
             "else 0 (the entering power), R the planar dipole (eq. 5); times Jensen's total "
             "diffuse reflectance of the half-space alpha' (e^(-k z0) + e^(-k (z0 + 2 zb)))/2, "
             "so that it is B/E0 like the other models and its flat limit r -> inf is lit's "
             "`local` column, Ft(eta, N.L) max(N.L, 0) times that reflectance, exactly.";
  }
  return "";
}

double PreintegratedLut::max_value() const {
  double m = 0;
  for (double v : value) m = std::max(m, v);
  return m;
}

double PreintegratedLut::max_error() const {
  double m = 0;
  for (double e : error) m = std::max(m, e);
  return m;
}

void validate_lut(const std::vector<Medium>& channels, const LutSpec& spec) {
  if (channels.empty()) throw ParameterError("channels", 0, "at least 1", "");
  for (const Medium& m : channels) validate(m);
  for (std::size_t c = 1; c < channels.size(); ++c)
    if (channels[c].eta != channels[0].eta)
      throw ParameterError("eta", channels[c].eta,
                           "the same for every channel (" + format_number(channels[0].eta) + ")",
                           "");
  require_size("width", spec.width);
  require_size("height", spec.height);
  require_in_range("tolerance", spec.tolerance, 1e-12, 1e-3, "");
  // Every row's radius lies strictly between the two (cell centres in curvature), so the
  // ends themselves need only be in the model's domain.
  double lo = 0;
  std::size_t lo_channel = 0;
  for (std::size_t c = 0; c < channels.size(); ++c) {
    if (min_radius_mm(channels[c]) > lo) lo = min_radius_mm(channels[c]), lo_channel = c;
  }
  const std::string why =
      " (1.01 z0 of channel " + channel_name(lo_channel, channels.size()) + ", z0 = " +
      format_number(1.0 / (channels[lo_channel].sigma_s_per_mm +
                           channels[lo_channel].sigma_a_per_mm)) +
      " mm; below --max-radius)";
  const std::string min_range = "[" + format_number(lo) + ", " +
                                format_number(std::min(spec.max_radius_mm, Domain::kRadiusMax)) +
                                ") mm" + why;
  // As validate_radius: 1.01 z0 computed two ways differs in the last bit; accept either.
  if (!(spec.min_radius_mm >= lo * (1 - 4 * DBL_EPSILON)))
    throw ParameterError("min-radius", spec.min_radius_mm, min_range, "mm");
  if (!(spec.max_radius_mm <= Domain::kRadiusMax))  // NaN too
    throw ParameterError("max-radius", spec.max_radius_mm,
                         "(--min-radius, " + format_number(Domain::kRadiusMax) + "] mm", "mm");
  if (!(spec.min_radius_mm < spec.max_radius_mm))
    throw ParameterError("min-radius", spec.min_radius_mm, min_range, "mm");
}

PreintegratedLut lut_axes(const std::vector<Medium>& channels, const LutSpec& spec) {
  validate_lut(channels, spec);
  PreintegratedLut lut;
  lut.spec = spec;
  lut.channels = channels;
  for (const Medium& m : channels) lut.quantities.push_back(derive(m));
  const double w = static_cast<double>(spec.width), h = static_cast<double>(spec.height);
  for (std::size_t i = 0; i < spec.width; ++i) {
    const double n = (2.0 * static_cast<double>(i) + 1 - w) / w;
    lut.n_dot_l.push_back(n);
    lut.angle_deg.push_back(std::min(180.0, std::acos(n) / kDegree));
  }
  const double c_min = 1 / spec.max_radius_mm, c_max = 1 / spec.min_radius_mm;
  for (std::size_t j = 0; j < spec.height; ++j) {
    const double c = c_min + (static_cast<double>(j) + 0.5) * (c_max - c_min) / h;
    lut.curvature_per_mm.push_back(c);
    lut.radius_mm.push_back(1 / c);
  }
  return lut;
}

PreintegratedLut preintegrated_lut(const std::vector<Medium>& channels, const LutSpec& spec,
                                   SeriesSummer* summer) {
  PreintegratedLut lut = lut_axes(channels, spec);
  const std::size_t nc = channels.size(), w = spec.width;
  lut.value.assign(spec.height * w * nc, 0.0);
  lut.error.assign(lut.value.size(), 0.0);
  auto store = [&](std::size_t row, std::size_t c, const std::vector<double>& value,
                   const std::vector<double>* error) {
    for (std::size_t i = 0; i < w; ++i) {
      const std::size_t k = (row * w + i) * nc + c;
      lut.value[k] = value[i];
      if (error) lut.error[k] = (*error)[i];
    }
  };
  if (spec.model == LutModel::penner) {
    rows_on_threads(
        spec.height,
        [&](std::size_t row) {
          for (std::size_t c = 0; c < nc; ++c) {
            const PennerProfile p =
                penner_profile(channels[c], lut.radius_mm[row], lut.angle_deg, spec.tolerance);
            store(row, c, p.value, &p.error);
          }
        },
        spec.cancel);
    return lut;
  }
  LitOptions options;
  options.tolerance = spec.tolerance;
  options.cancel = spec.cancel;
  const bool exact = spec.model == LutModel::exact || spec.model == LutModel::best;
  if (spec.model == LutModel::best) options.model = preset_model(ModelPreset::best);
  for (std::size_t row = 0; row < spec.height; ++row) {
    const std::vector<LitProfile> p =
        lit_profiles(channels, lut.radius_mm[row], lut.angle_deg, options, summer);
    for (std::size_t c = 0; c < nc; ++c) {
      store(row, c, exact ? p[c].exact : p[c].dipole, exact ? &p[c].exact_error : nullptr);
      if (exact)  // a value not above its error estimate is written as 0, and counted
        for (std::size_t i = 0; i < w; ++i)
          if (!p[c].significant(i)) {
            lut.value[(row * w + i) * nc + c] = 0;
            ++lut.below_error;
          }
    }
    if (!p.empty()) lut.summed_on = p[0].summed_on;
  }
  return lut;
}

}  // namespace sss
