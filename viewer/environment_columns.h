// The diffusion columns under an environment (issue #22), shared by `env`, `mc --light
// environment` and `figure environment`: lit's columns and wrap shading as a zonal response,
// and maps averaged over patches of normals.
#pragma once

#include <cstddef>
#include <vector>

#include "lighting/distant_light.h"
#include "lighting/environment_response.h"
#include "renderer/renderer_models.h"

namespace sss {

// lit's exact (LitOptions::model), dipole and local columns, energy-conserving wrap
// shading (Sloan et al. 2010) max(0, cos γ + w)/(1 + w)² with w = kWrap, scaled to return
// what `local` does under uniform light (the half-space's total diffuse reflectance times
// the mean transmittance T̄), and the renderer models' of one medium, as a zonal response.
constexpr double kWrap = 0.5;
ZonalColumnsFn lit_zonal_columns(const Medium& medium, double radius_mm,
                                 const LitOptions& options,
                                 const std::vector<RendererColumn>& renderer);

// The map averaged over each of W × H patches: `environment_map` on a grid `sub` times finer
// in both angles, each patch the solid-angle-weighted mean of its sub² pixels.
EnvironmentMap patch_averaged_map(const Environment& env, std::size_t channel,
                                  const ZonalColumnsFn& columns, std::size_t width,
                                  std::size_t height, std::size_t sub = 4);

}  // namespace sss
