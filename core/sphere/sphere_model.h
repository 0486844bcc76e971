// Which exact sphere solution: the source model along the entering light and the boundary
// condition on the sphere (PHYSICS.md §3, §8; issue #12). Every combination is the same
// physical quantity: exitance per unit total source strength α' (mm^-2 for the pencil
// beam), so α' times a column is the exitance per unit power entering.
//
//   point         one source of strength α' at z0 = 1/σt' under the entry point (the paper)
//   beam          sources along the refracted ray, density σs' e^{−σt' t} per unit power
//                 entering (t the path length inside, to where the ray leaves the sphere)
//   extrapolated  Φ = 0 on r = R0 + zb, exitance J = −D ∂Φ/∂r at R0 (the paper)
//   robin         the partial-current condition Φ + 2AD ∂Φ/∂r = 0 on r = R0, J = Φ/(2A)
//   grosjean      Grosjean's diffusion coefficient D = (2σa + σs')/(3σt'²) [HCJ13] for
//                 the series and free terms instead of 1/(3σt') (medium.h)
//   ff            [HCJ13]'s flux-and-fluence exitance with the boundary's A from the same
//                 Fresnel moments (medium.h: Exitance)
//   +ss           the single-scattering term added (sphere/single_scattering.h; issue #21):
//                 exact geometry, HG phase with the medium's g, unreduced σs and σt
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "medium.h"

namespace sss {

enum class SourceModel { point, beam };
enum class BoundaryModel { extrapolated, robin };

struct SphereModel {
  SourceModel source = SourceModel::point;
  BoundaryModel boundary = BoundaryModel::extrapolated;
  bool single_scattering = false;
  DiffusionCoefficient diffusion = DiffusionCoefficient::classical;
  Exitance exitance = Exitance::flux;
  bool operator==(const SphereModel& o) const {
    return source == o.source && boundary == o.boundary &&
           single_scattering == o.single_scattering && diffusion == o.diffusion &&
           exitance == o.exitance;
  }
  bool operator!=(const SphereModel& o) const { return !(*this == o); }
};

const char* source_name(SourceModel s);      // "point", "beam"
const char* boundary_name(BoundaryModel b);  // "extrapolated", "robin"
std::optional<SourceModel> source_from_name(const std::string& name);
std::optional<BoundaryModel> boundary_from_name(const std::string& name);

// "point/extrapolated", "beam/robin+ss", "beam/extrapolated/grosjean/ff+ss", ...: the
// short label of plots and tables.
std::string model_label(const SphereModel& m);
// One line for the `#` metadata and the status line, e.g. "beam of sources along the
// refracted ray; partial-current (Robin) boundary on R0, J = Φ/(2A)".
std::string model_description(const SphereModel& m);

// The medium's quantities as this model uses them (its diffusion coefficient and exitance).
MediumQuantities model_quantities(const Medium& medium, const SphereModel& m);

// Whether the pencil profile diverges where the beam enters and leaves, s = 0 and s = πR0
// (the beam of sources, single scattering): distances there are refused.
bool diverges_at_ends(const SphereModel& m);
// What diverges there, for messages: "the beam source" or "single scattering".
const char* diverging_term(const SphereModel& m);

// The four source × boundary combinations (no single scattering), the paper's first.
std::vector<SphereModel> all_sphere_models();

// Named models (issue #21, item 4): "paper", the paper's point/extrapolated (the default),
// and "best", the combination closest to photon transport over both of the issue's
// scoreboards (README, bench/anisotropy_scoreboard.sh), beam/robin: 6.4 % mean under the
// pencil beam and 2.9 % under the distant light over 27 media × g × R0, where point/robin,
// the pencil beam's best (5.1 %), is 9.8 % under the light. Its worst rings are not within
// the 10 % (docs/model_search.md).
enum class ModelPreset { paper, best };
const char* preset_name(ModelPreset p);  // "paper", "best"
std::optional<ModelPreset> preset_from_name(const std::string& name);
SphereModel preset_model(ModelPreset p);
// The preset a model is, if any.
std::optional<ModelPreset> preset_of(const SphereModel& m);

}  // namespace sss
