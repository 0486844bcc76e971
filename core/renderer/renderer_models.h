// Today's renderer models (issue #13) beside the exact sphere solutions: photon beam
// diffusion (renderer/photon_beam_diffusion.h), Christensen–Burley normalized diffusion
// (renderer/normalized_diffusion.h) and the directional dipole
// (renderer/directional_dipole.h). All three are planar; on a sphere they are evaluated as
// renderers do, at the chord |x_o − x_i|, and the directional dipole also sees the entry and
// exit normals and the refracted incident direction.
//
// Every column is the same quantity as the `profile` command's `exact` and `dipole`:
// exitance per unit area per unit total source strength α' (mm^-2). Each model file returns
// exitance per unit power entering the medium, E(r); the column is E/α', so that α' × column
// is again per unit power entering, and the Monte Carlo's pencil tally is T0 α' × column
// (T0 the entry's Fresnel transmittance), as for the exact solution.
//
// Under the distant light the column is B/E0 (core/lighting/distant_light.h):
//   B(γ)/E0 = R0² ∫ E(x_i, ω_i; x_o) Ft(η, μ_i) max(μ_i, 0) dΩ_i,
// the entry points' power Ft μ_i E0 dA_i times the model's exitance per unit power entering;
// photon beam diffusion in its oblique-incidence form and the directional dipole with the
// refracted direction of each entry point.
#pragma once

#include <atomic>
#include <optional>
#include <string>
#include <vector>

#include "medium.h"
#include "renderer/directional_dipole.h"
#include "renderer/photon_beam_diffusion.h"

namespace sss {

enum class RendererModel { pbd, burley, directional_dipole };

// A model's columns: photon beam diffusion with and without its single-scattering term;
// normalized diffusion with each of its three fits of s(A).
enum class RendererColumn {
  pbd,                 // multiple + single scattering (pbrt-v4's Sr)
  pbd_multiple,        // multiple scattering only
  burley,              // searchlight fit, ℓ = mean free path 1/σt'
  burley_diffuse,      // diffuse-surface fit, ℓ = mean free path (Cycles' fit)
  burley_dmfp,         // searchlight fit in the diffuse mean free path 1/σtr
  directional_dipole,  // [FHK14], with the modified tangent plane
};

const std::vector<RendererModel>& all_renderer_models();
const char* renderer_model_name(RendererModel m);  // "pbd", "burley", "directional-dipole"
std::optional<RendererModel> renderer_model_from_name(const std::string& name);
const std::vector<RendererColumn>& renderer_columns(RendererModel m);
const char* renderer_column_name(RendererColumn c);  // the CSV column: "burley_dmfp"
std::string renderer_column_description(RendererColumn c);  // for '# column:' lines
RendererModel model_of(RendererColumn c);

// The columns of several models, in the order given, each model once.
std::vector<RendererColumn> renderer_columns(const std::vector<RendererModel>& models);

// The medium as each model takes it, derived once: for normalized diffusion the surface
// albedo A is pbrt's ρ_eff of photon beam diffusion (the total diffuse reflectance per
// unit power entering, the quantity A stands for in [CB15]), as pbrt-v4 maps a diffuse
// reflectance to a medium (SubsurfaceFromDiffuse inverts the same ρ_eff).
struct RendererMedium {
  Medium medium;
  MediumQuantities quantities;
  double burley_albedo = 0;  // A = ρ_eff; NaN when not asked for
  PbdConstants pbd{};
  DirectionalDipoleConstants dirpole{};
};
// Validates. ρ_eff is an adaptive integral (~5–8 ms): with_burley_albedo false leaves it
// out for columns that do not need it (uses_burley_albedo).
RendererMedium renderer_medium(const Medium& medium, bool with_burley_albedo = true);
// Whether normalized diffusion is among `columns` (its A is ρ_eff).
bool uses_burley_albedo(const std::vector<RendererColumn>& columns);

struct NamedColumn {
  RendererColumn column;
  std::string name;
  std::vector<double> values;
};

// Pencil beam, normal incidence at the pole of a sphere of radius R0 (+inf: the half-space),
// exits at the geodesic distances s (validated as for `profile`): the column at each.
// Normalized diffusion is +inf at s = 0 (its 1/r); the others are finite there.
double renderer_pencil(const RendererMedium& m, RendererColumn c, double radius_mm,
                       double distance_mm);
std::vector<NamedColumn> renderer_pencil_columns(const Medium& medium, double radius_mm,
                                                 const std::vector<double>& distances_mm,
                                                 const std::vector<RendererColumn>& columns);

// Distant light: B/E0 at angles γ (degrees, [0, 180]) from the direction towards the light,
// integrated to `tolerance` relative where B ≥ 1e-3 of the flat surface's peak (adaptive
// Gauss–Kronrod over the angle between entry and exit; over its azimuth the doubled
// trapezoidal rule on whole rings, Gauss–Kronrod on clipped arcs). The half-space gives
// Ft(cos γ) cos γ times the model's total for that incidence.
// Photon beam diffusion's depth integral is the converged one (PbdDepthRule::converged);
// pbrt's 100 samples (PbdDepthRule::pbrt) stay available as the reference variant: they
// differ by 1e-4..1e-3 and cost ~1.5× more (`lit --models pbd`, R0 = 10 mm).
struct LitColumnOptions {
  double tolerance = 1e-6;
  const std::atomic<bool>* cancel = nullptr;
  PbdDepthRule pbd_depth = PbdDepthRule::converged;
};
std::vector<NamedColumn> renderer_lit_columns(const Medium& medium, double radius_mm,
                                              const std::vector<double>& angles_deg,
                                              const std::vector<RendererColumn>& columns,
                                              const LitColumnOptions& options = {});

}  // namespace sss
