// Medium parameters and the diffusion quantities derived from them (PHYSICS.md §1).
#pragma once

#include <string>

namespace sss {

// The valid domain of the model; everything outside is refused with a ParameterError.
struct Domain {
  static constexpr double kSigmaSMin = 0.01;   // mm^-1
  static constexpr double kSigmaSMax = 100.0;  // mm^-1
  static constexpr double kSigmaAMin = 0.0;    // mm^-1 (zero included)
  static constexpr double kSigmaAMax = 10.0;   // mm^-1
  static constexpr double kEtaMin = 1.0;
  static constexpr double kEtaMax = 2.0;
  static constexpr double kGMin = 0.0;   // Henyey–Greenstein anisotropy (issue #21)
  static constexpr double kGMax = 0.99;
  static constexpr double kRadiusOverZ0Min = 1.01;  // the source must lie inside the sphere
  static constexpr double kRadiusMax = 1e4;         // mm; infinity means the half-space
  static constexpr double kHalfSpaceDistanceMax = 1e6;  // mm, on the half-space
};

struct Medium {
  double sigma_s_per_mm = 1.0;  // reduced scattering σs'
  double sigma_a_per_mm = 0.01; // absorption σa
  double eta = 1.3;             // relative refractive index n_inside/n_outside
  // Henyey–Greenstein anisotropy of the phase function. The diffusion models see only
  // σs' (similarity); the terms that follow single scattering use σs = σs'/(1 − g), g.
  double g = 0.0;
};

// σs = σs'/(1 − g) and σt = σs + σa: the coefficients of the unreduced transport.
double scattering_per_mm(const Medium& medium);
double extinction_per_mm(const Medium& medium);

struct MediumQuantities {
  double sigma_t_per_mm;   // σt' = σs' + σa
  double albedo;           // α' = σs'/σt'
  double diffusion_mm;     // D = 1/(3σt')
  double sigma_tr_per_mm;  // k = sqrt(3 σa σt')
  double z0_mm;            // depth of the real source, 1/σt'
  double fresnel_diffuse;  // Fdr(η), [JMLH01] polynomial fit
  double mismatch;         // A = (1 + Fdr)/(1 − Fdr)
  double zb_mm;            // extrapolation distance 2AD
  // The exitance the exact models report, c_e J + c_phi Φ (J = −D ∂Φ/∂n the flux out):
  // the paper's flux J (c_e = 1, c_phi = 0), or [HCJ13]'s flux and fluence.
  double c_e = 1, c_phi = 0;
};

// How the exact sphere models turn the fluence at the surface into exitance (issue #21):
//   flux           J = −D ∂Φ/∂n (the paper; robin: Φ/(2A)), A = (1 + Fdr)/(1 − Fdr) with
//                  [JMLH01]'s fit of Fdr
//   flux_fluence   [HCJ13]'s (pbrt-v4's cPhi, cE): (1 − 2C1)/4 Φ + (1 − 3C2)/2 J with the
//                  internal Fresnel moments C_i (optics/fresnel.h), and the boundary's
//                  A = (1 + 3C2)/(1 − 2C1) from the same moments; on the robin boundary
//                  that exitance is Φ/(2A) itself
enum class Exitance { flux, flux_fluence };
const char* exitance_name(Exitance e);  // "flux", "flux-fluence"

// Throws ParameterError naming the first parameter outside Domain.
void validate(const Medium& medium);

// The diffusion coefficient of the exact sphere models (issue #21): classical
// D = 1/(3σt'), as the paper and [JMLH01], or Grosjean's D = (2σa + σs')/(3σt'²) [HCJ13],
// which photon beam diffusion uses (equal at σa = 0).
enum class DiffusionCoefficient { classical, grosjean };
const char* diffusion_name(DiffusionCoefficient d);  // "classical", "grosjean"

// Validates, then derives §1's quantities; with Grosjean's D, σtr = sqrt(σa/D) and
// zb = 2AD follow it (z0 = 1/σt' and α' stay).
MediumQuantities derive(const Medium& medium,
                        DiffusionCoefficient diffusion = DiffusionCoefficient::classical,
                        Exitance exitance = Exitance::flux);

// Smallest radius the sphere model accepts for this medium: 1.01·z0.
double min_radius_mm(const Medium& medium);

// Throws ParameterError unless radius is +inf (half-space) or in [1.01·z0, 1e4] mm.
void validate_radius(const Medium& medium, double radius_mm);

std::string to_string(const Medium& medium);

}  // namespace sss
