// Monte Carlo photon transport in a sphere or a half-space (the truth both diffusion models
// approximate), with standard errors from independent batches. Pencil beam: exitance per
// ring of geodesic distance from the entry, per unit area and unit incident power. Distant
// light (sphere only, PHYSICS.md §7): exitance per unit irradiance per ring of γ, the angle
// between the exit's normal and the direction towards the light. The walk itself is
// core/mc_transport.h, shared with the OpenCL kernel; this is the CPU reference and the
// tallying both backends use.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "mc_transport.h"
#include "renderer/renderer_models.h"
#include "sphere/sphere_model.h"
#include "medium.h"

namespace sss {

// pencil: a beam entering normally at the pole; directional: a distant collimated light
// from +z over the sphere's whole projected disk.
enum class McLight { pencil, directional };

struct McOptions {
  // σs' (reduced, as everywhere in the program: issue #21); the walk scatters with
  // σs = σs'/(1 − g).
  double sigma_s_per_mm = 1, sigma_a_per_mm = 0.01;
  double g = 0;  // Henyey–Greenstein, in [0, 0.99]; 0 isotropic
  double eta = 1.3;
  double radius_mm = 10;                              // inf: the half-space (pencil only)
  McLight light = McLight::pencil;
  std::uint64_t photons = 100000;
  std::uint64_t seed = 1;
  std::uint64_t first_photon = 0;  // photon indices [first, first + photons): continue a run
  int batches = 10;                // for the standard errors
  // pencil: increasing, from ≥ 0: ring i is [edge i, edge i+1) of geodesic distance.
  std::vector<double> ring_edges_mm;
  // directional: increasing γ in [0, 180]; ring i is [a_i − w/2, a_i + w/2] ∩ [0, 180], w the
  // width. Rings overlap when w exceeds their spacing: an exit then counts in each of them.
  std::vector<double> ring_angles_deg;
  double ring_width_deg = 2;
  std::uint32_t max_interactions = 10'000'000;
  double roulette_threshold = 1e-4, roulette_survival = 0.1;
};

// Throws ParameterError naming the bad option.
void validate(const McOptions& options);

// The walk's parameters (shared struct) for these options.
sss_mc_setup mc_setup(const McOptions& options);

// Fresnel transmittance of the normally incident beam into the medium, 1 − ((η−1)/(η+1))².
double entry_transmittance(double eta);

// The rings as intervals of the exit's geodesic distance from the pole (0, 0, R0), what the
// walk reports: [inner, outer), the last closed; R0 γ under the distant light. Both lists are
// non-decreasing, so the rings holding an exit are consecutive.
struct McRings {
  std::vector<double> inner_mm, outer_mm;
};
McRings mc_rings(const McOptions& options);

// Sums per batch: what the tallies add up; two runs over disjoint photon ranges merge.
struct McTally {
  int batches = 0;
  std::vector<std::uint64_t> photons;           // per batch
  std::vector<std::vector<double>> ring_weight;  // [batch][ring]
  std::vector<double> reflected, absorbed, lost, roulette, specular;  // per batch, photon weights
  void resize(int batches, std::size_t rings);
  void add(const sss_mc_photon& p, std::uint64_t photon_index, const McRings& rings);
  void merge(const McTally& other);
};

struct McEstimate {
  double value = 0, standard_error = 0;
};

struct McResult {
  std::vector<double> ring_inner_mm, ring_outer_mm, ring_centre_mm;  // as McRings
  std::vector<double> ring_angle_deg;  // directional: the angle each ring lies around
  // Per ring: pencil, mm^-2 per unit incident power; directional, per unit irradiance.
  std::vector<McEstimate> exitance;
  // Fractions of the incident power (directional: of the power hitting the projected disk):
  // diffusely reflected, absorbed, left inside at the interaction cap; `specular` is the
  // entry's Fresnel reflection, exact (standard error 0) for the pencil, sampled otherwise.
  McEstimate reflected, absorbed, lost, roulette_balance, specular;
  std::uint64_t photons = 0;
  double seconds = 0;
  std::string backend;
};

// Mean and standard error of the mean over batches of per-photon averages: batch b's mean
// is scale · sums[b]/photons[b].
McEstimate batch_estimate(const std::vector<std::uint64_t>& photons,
                          const std::vector<double>& sums, double scale);

// Ring areas on the sphere, 2π R0² (cos θ1 − cos θ2), or the plane, π (ρ2² − ρ1²).
double ring_area_mm2(double radius_mm, double inner_mm, double outer_mm);

// Normalises a tally. Pencil: each photon carries the entry transmittance of the unit
// incident power. Directional: each carries π R0²/N of the power on the disk, E0 π R0².
McResult mc_estimate(const McOptions& options, const McTally& tally);

// The diffusion solutions as the Monte Carlo measures them, averaged over each ring's area
// by 8-point Gauss–Legendre, for the medium (σs', σa, η, g). Pencil: T0 α' R (T0 the entry's
// transmittance, α' = σs'/σt'); on the half-space exact = dipole = the planar dipole.
// Directional: B/E0 of core/lighting/distant_light.h. exact and dipole are NaN for every
// ring when R0 < 1.01 z0 (no sphere solution; `note` says so).
// `model` is the exact sphere solution of the chosen source and boundary (equal to `exact`
// for the paper's, the default); its label is `model_label(which)`.
// `renderer` holds the renderer models' columns asked for (renderer/renderer_models.h), as
// the Monte Carlo measures them, in the same way.
struct DiffusionRings {
  std::vector<double> exact, dipole, model;
  SphereModel which;
  std::vector<NamedColumn> renderer;
  std::string note;
};
DiffusionRings diffusion_rings(const McOptions& options, const SphereModel& model = {},
                               const std::vector<RendererColumn>& renderer = {});

// Progress callback: photons done so far; may be called from worker threads, serialised.
using McProgress = std::function<void(std::uint64_t done, std::uint64_t total)>;

// The CPU reference, on every hardware thread; stops early (Cancelled) when *cancel is set.
McTally mc_run_cpu(const McOptions& options, const McProgress& progress = {},
                   const std::atomic<bool>* cancel = nullptr);

}  // namespace sss
