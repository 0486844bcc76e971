// Monte Carlo photon transport under an environment (issue #22): the distant light's walk
// (mc_transport.h, light from +z over the projected disk) with each photon's light
// direction ω drawn from the environment and its exit turned from the light's frame into
// the world's. The walk is azimuthally symmetric about the light, so an exit at the angle γ
// from it has a uniform azimuth ψ independent of γ: drawn afresh (its own random stream),
// the exit normal is γ, ψ about ω.
//
// ω is drawn from the suns (probability ∝ irradiance E_s) and from the smooth part's |L| on a
// grid of cells (∝ |L(centre)| ΔΩ, uniform in each cell), each photon weighted by
// πR0² L(ω)/p(ω), so a smooth part of either sign is sampled without bias (no clamping).
// Exitance per patch of normals (the lat-long patches of `env`), per unit of the radiance as
// given: the weight leaving through the patch over its area R0² ΔΩ.
#pragma once

#include <atomic>
#include <cstddef>
#include <vector>

#include "lighting/environment.h"
#include "monte_carlo.h"

namespace sss {

struct McEnvironmentOptions {
  McOptions walk;           // σs', σa, g, η, R0, photons, seed, batches (light: directional)
  Environment environment;  // one channel of it is used
  std::size_t channel = 0;
  std::size_t width = 16, height = 8;  // patches: θ = (j + ½) 180°/H, φ = −180° + (i + ½) 360°/W
  std::size_t grid_width = 128, grid_height = 64;  // the smooth part's sampling cells
};

struct McEnvironmentResult {
  std::vector<double> theta_deg, phi_deg;  // patch centres, row-major
  std::vector<McEstimate> exitance;        // per patch
  double power = 0;                        // πR0² (Σ E_s + ∫ L dω), the power on the sphere
  McEstimate reflected;                    // fraction of `power` that leaves diffusely
  std::uint64_t photons = 0;
};

// Throws ParameterError (the walk's options, width/height in [1, 1024]) and EnvironmentError
// (an environment with no light: Σ E_s + ∫ |L| dω = 0).
McEnvironmentResult mc_environment_cpu(const McEnvironmentOptions& options,
                                       const McProgress& progress = {},
                                       const std::atomic<bool>* cancel = nullptr);

}  // namespace sss
