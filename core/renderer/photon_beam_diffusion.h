// Photon beam diffusion [HCJ13] (Habel, Christensen, Jarosz 2013, "Photon Beam Diffusion:
// A Hybrid Monte Carlo Method for Subsurface Scattering", Computer Graphics Forum 32(4),
// EGSR), as pbrt-v4 evaluates it (mmp/pbrt-v4 src/pbrt/bssrdf.cpp: BeamDiffusionMS,
// BeamDiffusionSS; pbrt-v3 src/core/bssrdf.cpp is the same; described in Pharr, Jakob,
// Humphreys, "Physically Based Rendering" 3rd ed., §15.5). Planar: a half-space with the
// Grosjean diffusion coefficient and the fluence-and-flux exitance, isotropic scattering
// (g = 0, so σs = σs' and pbrt's sigma_s is our Medium::sigma_s_per_mm).
//
// Every function returns exitance (power leaving through the surface, after the exit's
// Fresnel) per unit area and per unit power entering the medium, mm^-2, with pbrt-v4's
// own albedo factors (documented in the .cpp). The program's columns are this divided by
// α' (core/renderer/renderer_models.h).
#pragma once

#include "medium.h"
#include "renderer/vec3.h"

namespace sss {

// pbrt-v4's depth quadrature: 100 midpoint samples of the exponential depth distribution.
constexpr int kPbrtDepthSamples = 100;

// The per-medium constants of BeamDiffusionMS/SS (g = 0: σs' = σs, σt' = σt, ρ' = ρ).
struct PbdConstants {
  double sigma_t;   // σt' = σs' + σa
  double rho;       // ρ' = σs'/σt'
  double d_g;       // Grosjean's D_G = (2σa + σs')/(3σt'²), PBR eq. 15.24
  double sigma_tr;  // sqrt(σa/D_G)
  // −ze = 2 D_G (1 + 3 FM2)/(1 − 2 FM1), PBR eq. 15.28: the height of the extrapolated
  // plane above the surface.
  double h;
  double c_phi;  // (1 − 2 FM1)/4, PBR eq. 15.31
  double c_e;    // (1 − 3 FM2)/2, PBR eq. 15.32
  double eta;
};
// Validates the medium (ParameterError naming the parameter), then derives the constants.
PbdConstants pbd_constants(const Medium& medium);

// How the integral along the beam is evaluated. Both parts are ρ' ∫ σt' e^{−σt' t} f(t) dt
// over the path length t (single scattering from the escape depth t1 on).
enum class PbdDepthRule {
  pbrt,       // pbrt-v4's kPbrtDepthSamples midpoint samples in u = 1 − e^{−σt' t}: off the
              // integral by 1e-4..1e-3 (the integrand is (1 − u)^{σtr/σt'} at u → 1), and
              // finite at r = 0 where the integral is not
  converged,  // the integral itself, 24–100 nodes (photon_beam_diffusion.cpp): multiple
              // scattering to ~2e-8 relative (8e-8 at η = 1), single scattering to ~1e-6
              // of the total next to the entry (1e-5 at η = 1)
  reference,  // the integral adaptively to ~1e-13 relative: slow, for the tests
};

// Both parts of the oblique form at once, for hot loops: the constants derived once and
// the geometry trusted (a refracted direction into the medium, an exit on the surface, as
// pbd_oblique_multiple_scattering checks them). Each part only where asked.
struct PbdParts {
  double multiple = 0, single = 0;
};
PbdParts pbd_oblique_parts(const PbdConstants& c, Vec3 refracted, Vec3 exit, PbdDepthRule rule,
                           bool with_multiple, bool with_single);

// Normal incidence, exit at distance r on the surface (r ≥ 0; r = 0 finite).
// Throws ParameterError for an invalid medium, r not finite or < 0 ("distance"), or
// depth_samples < 1 ("depth_samples").
double pbd_multiple_scattering(const Medium& medium, double r_mm,
                               int depth_samples = kPbrtDepthSamples);
double pbd_single_scattering(const Medium& medium, double r_mm,
                             int depth_samples = kPbrtDepthSamples);

// The oblique-incidence form of [HCJ13] for a beam refracted into the medium along the
// unit direction `refracted` (in the surface frame: surface z = 0, outward normal +z, so
// refracted.z < 0), exit at the surface offset `exit` (exit.z = 0) from the entry point.
// Real sources at t·refracted, their images mirrored in the extrapolated plane above the
// surface, 3-D distances; single scattering along the oblique ray with the exit's
// refraction (the generalisation is derived and documented in the .cpp).
// Equal to the normal-incidence functions when refracted = (0, 0, −1).
// `refracted` must be a possible refracted direction: |length − 1| ≤ 1e-9, z < 0 and
// sin θ = sqrt(x² + y²) ≤ 1/η (ParameterError "refracted" otherwise); `exit` finite with
// |exit.z| ≤ 1e-12 (1 + |exit.x| + |exit.y|) ("exit").
double pbd_oblique_multiple_scattering(const Medium& medium, Vec3 refracted, Vec3 exit,
                                       int depth_samples = kPbrtDepthSamples);
double pbd_oblique_single_scattering(const Medium& medium, Vec3 refracted, Vec3 exit,
                                     int depth_samples = kPbrtDepthSamples);

// pbrt's ρ_eff: the total ∫ (multiple + single) 2π r dr at normal incidence, per unit
// power entering. pbrt gets it by Catmull–Rom integration of its tabulated profile
// (ComputeBeamDiffusionBSSRDF); here the same function of r is integrated accurately
// (adaptive Gauss–Kronrod over geometrically graded panels, relative error ~1e-11).
double pbd_total_reflectance(const Medium& medium);
// Its two parts, for any depth quadrature: ∫ multiple 2πr dr and ∫ single 2πr dr.
double pbd_total_multiple_scattering(const Medium& medium,
                                     int depth_samples = kPbrtDepthSamples);
double pbd_total_single_scattering(const Medium& medium,
                                   int depth_samples = kPbrtDepthSamples);

// pbrt-v4's helpers, as the model uses them (mmp/pbrt-v4
// src/pbrt/util/scattering.h/.cpp).
namespace pbrt {
// Polynomial fits of the Fresnel moments ∫₀¹ Fr(μ) μ^i dμ (i = 1, 2) for light inside a
// medium of relative index eta (n_inside/n_outside) meeting its boundary: for eta > 1 the
// internal reflection, total beyond the critical angle. (FresnelMoment1, FresnelMoment2.)
double fresnel_moment1(double eta);
double fresnel_moment2(double eta);
// Unpolarised dielectric Fresnel reflectance (FrDielectric): eta = n_t/n_i for light
// arriving from the side the normal points to (cos_theta_i > 0); cos_theta_i < 0 means
// from the other side, and eta is inverted. 1 under total internal reflection.
double fr_dielectric(double cos_theta_i, double eta);
}  // namespace pbrt

}  // namespace sss
