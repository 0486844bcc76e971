#include "sphere/sphere_model.h"

namespace sss {

const char* source_name(SourceModel s) { return s == SourceModel::point ? "point" : "beam"; }

const char* boundary_name(BoundaryModel b) {
  return b == BoundaryModel::extrapolated ? "extrapolated" : "robin";
}

std::optional<SourceModel> source_from_name(const std::string& name) {
  if (name == "point") return SourceModel::point;
  if (name == "beam") return SourceModel::beam;
  return std::nullopt;
}

std::optional<BoundaryModel> boundary_from_name(const std::string& name) {
  if (name == "extrapolated") return BoundaryModel::extrapolated;
  if (name == "robin") return BoundaryModel::robin;
  return std::nullopt;
}

std::string model_label(const SphereModel& m) {
  return std::string(source_name(m.source)) + "/" + boundary_name(m.boundary) +
         (m.diffusion == DiffusionCoefficient::grosjean ? "/grosjean" : "") +
         (m.exitance == Exitance::flux_fluence ? "/ff" : "") +
         (m.single_scattering ? "+ss" : "");
}

std::string model_description(const SphereModel& m) {
  const std::string source = m.source == SourceModel::point
                                 ? "point source at z0 = 1/sigma_t'"
                                 : "beam of sources along the refracted ray";
  const std::string boundary = m.boundary == BoundaryModel::extrapolated
                                   ? "extrapolated boundary (fluence 0 on R0 + zb)"
                                   : "partial-current (Robin) boundary on R0, J = fluence/(2A)";
  return source + "; " + boundary +
         (m.diffusion == DiffusionCoefficient::grosjean
              ? "; Grosjean's diffusion coefficient D = (2 sigma_a + sigma_s')/(3 sigma_t'^2)"
              : "") +
         (m.exitance == Exitance::flux_fluence
              ? "; flux-and-fluence exitance (1 - 2C1)/4 fluence + (1 - 3C2)/2 flux, A = (1 + 3C2)/(1 - 2C1)"
              : "") +
         (m.single_scattering
              ? "; plus single scattering (exact geometry, Henyey-Greenstein phase with g)"
              : "");
}

MediumQuantities model_quantities(const Medium& medium, const SphereModel& m) {
  return derive(medium, m.diffusion, m.exitance);
}

bool diverges_at_ends(const SphereModel& m) {
  return m.source == SourceModel::beam || m.single_scattering;
}

const char* diverging_term(const SphereModel& m) {
  return m.source == SourceModel::beam ? "the beam source" : "single scattering";
}

std::vector<SphereModel> all_sphere_models() {
  return {{SourceModel::point, BoundaryModel::extrapolated},
          {SourceModel::point, BoundaryModel::robin},
          {SourceModel::beam, BoundaryModel::extrapolated},
          {SourceModel::beam, BoundaryModel::robin}};
}

const char* preset_name(ModelPreset p) { return p == ModelPreset::paper ? "paper" : "best"; }

std::optional<ModelPreset> preset_from_name(const std::string& name) {
  for (ModelPreset p : {ModelPreset::paper, ModelPreset::best})
    if (name == preset_name(p)) return p;
  return std::nullopt;
}

SphereModel preset_model(ModelPreset p) {
  if (p == ModelPreset::paper) return SphereModel{};
  SphereModel best;
  best.source = SourceModel::beam;
  best.boundary = BoundaryModel::robin;
  return best;
}

std::optional<ModelPreset> preset_of(const SphereModel& m) {
  for (ModelPreset p : {ModelPreset::paper, ModelPreset::best})
    if (m == preset_model(p)) return p;
  return std::nullopt;
}

}  // namespace sss
