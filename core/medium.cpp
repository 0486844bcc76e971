#include "medium.h"

#include <cfloat>
#include <cmath>

#include "optics/fresnel.h"
#include "parameter_error.h"

namespace sss {

void validate(const Medium& m) {
  require_in_range("sigma_s", m.sigma_s_per_mm, Domain::kSigmaSMin, Domain::kSigmaSMax,
                   "mm^-1");
  require_in_range("sigma_a", m.sigma_a_per_mm, Domain::kSigmaAMin, Domain::kSigmaAMax,
                   "mm^-1");
  require_in_range("eta", m.eta, Domain::kEtaMin, Domain::kEtaMax, "");
  require_in_range("g", m.g, Domain::kGMin, Domain::kGMax, "");
}

double scattering_per_mm(const Medium& m) { return m.sigma_s_per_mm / (1 - m.g); }
double extinction_per_mm(const Medium& m) { return scattering_per_mm(m) + m.sigma_a_per_mm; }

const char* diffusion_name(DiffusionCoefficient d) {
  return d == DiffusionCoefficient::classical ? "classical" : "grosjean";
}

const char* exitance_name(Exitance e) {
  return e == Exitance::flux ? "flux" : "flux-fluence";
}

MediumQuantities derive(const Medium& m, DiffusionCoefficient diffusion, Exitance exitance) {
  validate(m);
  MediumQuantities q;
  q.sigma_t_per_mm = m.sigma_s_per_mm + m.sigma_a_per_mm;
  q.albedo = m.sigma_s_per_mm / q.sigma_t_per_mm;
  if (diffusion == DiffusionCoefficient::classical) {
    q.diffusion_mm = 1.0 / (3.0 * q.sigma_t_per_mm);
    q.sigma_tr_per_mm = std::sqrt(3.0 * m.sigma_a_per_mm * q.sigma_t_per_mm);
  } else {
    q.diffusion_mm = (2 * m.sigma_a_per_mm + m.sigma_s_per_mm) /
                     (3.0 * q.sigma_t_per_mm * q.sigma_t_per_mm);
    q.sigma_tr_per_mm = std::sqrt(m.sigma_a_per_mm / q.diffusion_mm);
  }
  q.z0_mm = 1.0 / q.sigma_t_per_mm;
  const double eta = m.eta;
  q.fresnel_diffuse = -1.440 / (eta * eta) + 0.710 / eta + 0.668 + 0.0636 * eta;
  q.mismatch = (1.0 + q.fresnel_diffuse) / (1.0 - q.fresnel_diffuse);
  if (exitance == Exitance::flux_fluence) {
    const double c1 = internal_fresnel_moment(eta, 1), c2 = internal_fresnel_moment(eta, 2);
    q.mismatch = (1 + 3 * c2) / (1 - 2 * c1);
    q.c_phi = 0.25 * (1 - 2 * c1);
    q.c_e = 0.5 * (1 - 3 * c2);
  }
  q.zb_mm = 2.0 * q.mismatch * q.diffusion_mm;
  return q;
}

double min_radius_mm(const Medium& m) {
  return Domain::kRadiusOverZ0Min / (m.sigma_s_per_mm + m.sigma_a_per_mm);
}

void validate_radius(const Medium& m, double radius_mm) {
  if (radius_mm == INFINITY) return;
  const double lo = min_radius_mm(m);
  // 1.01 z0 written as 1.01·(1/σt') or 1.01/σt' differs in the last bit: accept either.
  if (radius_mm >= lo * (1 - 4 * DBL_EPSILON) && radius_mm <= Domain::kRadiusMax) return;
  throw ParameterError("radius", radius_mm,
                       "[" + format_number(lo) + ", " + format_number(Domain::kRadiusMax) +
                           " mm] (from 1.01 z0, z0 = 1/(sigma_s + sigma_a) = " +
                           format_number(1.0 / (m.sigma_s_per_mm + m.sigma_a_per_mm)) +
                           " mm; 'inf' for the half-space)",
                       "mm");
}

std::string to_string(const Medium& m) {
  return "sigma_s=" + format_number(m.sigma_s_per_mm) +
         " mm^-1, sigma_a=" + format_number(m.sigma_a_per_mm) +
         " mm^-1, eta=" + format_number(m.eta) + (m.g != 0 ? ", g=" + format_number(m.g) : "");
}

}  // namespace sss
