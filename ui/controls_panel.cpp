#include "controls_panel.h"

#include <initializer_list>
#include <optional>
#include <string>

#include <imgui.h>

#include "materials.h"  // the preset table (data only)

namespace sss::ui {
namespace {

// Today's renderer models (core/renderer/renderer_models.h): checkboxes for the columns
// overlaid on the plots, as many to a row as fit, and the combo for the sphere's right
// half. Each change recomputes like a parameter (only the renderer columns; the rest is
// kept).
// A combo over one of the exact model's enums, its items the model's own names (listed
// in the enum's order), with a tooltip.
template <class E>
void model_combo(const char* label, E& value, std::initializer_list<E> all,
                 const char* (*name)(E), const char* tooltip) {
  std::string items;
  for (E e : all) items += std::string(name(e)) + '\0';
  int index = static_cast<int>(value);
  if (ImGui::Combo(label, &index, items.c_str())) value = static_cast<E>(index);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", tooltip);
}

void draw_renderer_models(ExplorerParams& p) {
  ImGui::AlignTextToFramePadding();
  ImGui::TextUnformatted("Renderer models");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Overlay renderer models on the reflectance curves and the terminator\n"
                      "plot (planar models evaluated at the chord, as renderers do)");
  const std::vector<RendererColumn>& columns = all_renderer_columns();
  const ImGuiStyle& style = ImGui::GetStyle();
  const float right_edge = ImGui::GetWindowPos().x + ImGui::GetWindowContentRegionMax().x;
  for (std::size_t i = 0; i < columns.size(); ++i) {
    const RendererColumn c = columns[i];
    const float width = ImGui::GetFrameHeight() + style.ItemInnerSpacing.x +
                        ImGui::CalcTextSize(renderer_column_name(c)).x;
    if (i > 0 && ImGui::GetItemRectMax().x + style.ItemSpacing.x + width <= right_edge)
      ImGui::SameLine();
    bool on = overlaid(p, c);
    if (ImGui::Checkbox(renderer_column_name(c), &on)) set_overlaid(p, c, on);
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("%s", renderer_column_description(c).c_str());
  }
  const std::string current = right_half_name(p);
  if (ImGui::BeginCombo("Right half", current.c_str())) {
    if (ImGui::Selectable("dipole", !p.right_half)) p.right_half.reset();
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("The paper's dipole on the sphere (Fig. 1)");
    for (RendererColumn c : columns) {
      if (ImGui::Selectable(renderer_column_name(c), p.right_half == c)) p.right_half = c;
      if (ImGui::IsItemHovered())
        ImGui::SetTooltip("%s", renderer_column_description(c).c_str());
    }
    ImGui::EndCombo();
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("What the right half of the sphere shows; the left half is the exact\n"
                      "solution. Under the distant light pbd and directional-dipole take\n"
                      "seconds to a minute (a 2-D integral per angle), in the background:\n"
                      "that half shows the dipole until then, and after a drag.");
}

}  // namespace

ControlsResult draw_controls(ExplorerParams& p, const ExplorerStatus& status,
                             int opencl_devices, const std::vector<NamedMedium>& user_materials,
                             const std::string& materials_note) {
  const ExplorerParams before = p;
  ControlsResult r;
  const auto& materials = jensen_materials();
  const char* current = p.material >= 0 ? materials[p.material].name : "Custom";
  if (ImGui::BeginCombo("Material", current)) {
    if (ImGui::Selectable("Custom", p.material < 0)) p.material = -1;
    for (int i = 0; i < static_cast<int>(materials.size()); ++i) {
      if (ImGui::Selectable(materials[i].name, p.material == i)) {
        p.material = i;
        p.linked = false;  // a preset's channels differ
        p.sigma_s_per_mm = materials[i].sigma_s_per_mm;
        p.sigma_a_per_mm = materials[i].sigma_a_per_mm;
        p.eta = materials[i].eta;
      }
    }
    if (!user_materials.empty()) ImGui::Separator();
    for (const NamedMedium& m : user_materials) {
      if (ImGui::Selectable((m.name + "##user").c_str(), false)) {
        p.material = -1;  // the user's: a custom medium with its values
        p.linked = false;
        p.rgb = true;
        p.sigma_s_per_mm = m.sigma_s_per_mm;
        p.sigma_a_per_mm = m.sigma_a_per_mm;
        p.eta = m.eta;
      }
    }
    ImGui::EndCombo();
  }
  static char material_name[64] = "";
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x * 0.55f);
  ImGui::InputTextWithHint("##material name", "name to save as", material_name, sizeof material_name);
  ImGui::SameLine();
  if (ImGui::SmallButton("Save material") && material_name[0] != '\0') r.save_material = material_name;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Save these coefficients and eta by name, listed after the presets\n"
                      "(in $XDG_CONFIG_HOME/sss-explorer/materials.json)");
  if (!materials_note.empty()) ImGui::TextWrapped("%s", materials_note.c_str());
  ImGui::Checkbox("RGB", &p.rgb);
  ImGui::SameLine();
  if (ImGui::Checkbox("Link channels", &p.linked) && p.linked) {
    // Linking makes the channels one: all take the red channel's values.
    if (p.sigma_s_per_mm != std::array<double, 3>{p.sigma_s_per_mm[0], p.sigma_s_per_mm[0], p.sigma_s_per_mm[0]} ||
        p.sigma_a_per_mm != std::array<double, 3>{p.sigma_a_per_mm[0], p.sigma_a_per_mm[0], p.sigma_a_per_mm[0]})
      p.material = -1;
    p.sigma_s_per_mm.fill(p.sigma_s_per_mm[0]);
    p.sigma_a_per_mm.fill(p.sigma_a_per_mm[0]);
  }
  const ImGuiSliderFlags log = ImGuiSliderFlags_Logarithmic;
  auto slider = [](const char* label, double* v, double lo, double hi, const char* format,
                   ImGuiSliderFlags flags) {
    return ImGui::SliderScalar(label, ImGuiDataType_Double, v, &lo, &hi, format, flags);
  };
  const char* names[3] = {"r", "g", "b"};
  const int channels = p.rgb && !p.linked ? 3 : 1;
  bool coefficient_edit = false;
  for (int c = 0; c < channels; ++c) {
    ImGui::PushID(c);
    char label[32];
    std::snprintf(label, sizeof label, "sigma_s' %s (mm^-1)", channels > 1 ? names[c] : "");
    coefficient_edit |= slider(label, &p.sigma_s_per_mm[c], 0.01, 100.0, "%.4g", log);
    r.dragging |= ImGui::IsItemActive();
    std::snprintf(label, sizeof label, "sigma_a %s (mm^-1)", channels > 1 ? names[c] : "");
    coefficient_edit |= slider(label, &p.sigma_a_per_mm[c], 0.0, 10.0, "%.4g", log);
    r.dragging |= ImGui::IsItemActive();
    ImGui::PopID();
  }
  if (coefficient_edit) {
    p.material = -1;
    if (p.linked) {  // one slider sets every channel (mono uses only the first)
      p.sigma_s_per_mm = {p.sigma_s_per_mm[0], p.sigma_s_per_mm[0], p.sigma_s_per_mm[0]};
      p.sigma_a_per_mm = {p.sigma_a_per_mm[0], p.sigma_a_per_mm[0], p.sigma_a_per_mm[0]};
    }
  }
  if (slider("eta", &p.eta, 1.0, 2.0, "%.3f", 0)) p.material = -1;
  r.dragging |= ImGui::IsItemActive();
  slider("g (anisotropy)", &p.g, 0.0, 0.99, "%.3f", 0);
  r.dragging |= ImGui::IsItemActive();
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Henyey-Greenstein g of every channel. The sliders set sigma_s';\n"
                      "the diffusion models see only it, single scattering and the\n"
                      "Monte Carlo use sigma_s = sigma_s'/(1 - g) and the phase function");
  ImGui::BeginDisabled(p.half_space);
  slider("Radius (mm)", &p.radius_mm, 0.5, 10000.0, "%.4g", log);
  r.dragging |= ImGui::IsItemActive();
  ImGui::EndDisabled();
  ImGui::SameLine();
  ImGui::Checkbox("inf", &p.half_space);
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("Half-space: the planar dipole is exact");

  // The exact side's model (sphere/sphere_model.h): a change recomputes like a parameter.
  // The named models first; "custom" is any other combination of the combos below.
  const std::optional<ModelPreset> preset = preset_of(p.model);
  int preset_item = preset ? static_cast<int>(*preset) : 2;
  if (ImGui::Combo("Model", &preset_item,
                   "paper (point/extrapolated)\0best (beam/robin)\0custom\0") &&
      preset_item < 2)
    p.model = preset_model(static_cast<ModelPreset>(preset_item));
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("paper: the paper's point source and extrapolated boundary\n"
                      "best: the combination closest to photon transport on the README's\n"
                      "scoreboards (6.4 %% mean under the pencil beam, 2.9 %% under the light)\n"
                      "custom: set by the combos below");
  model_combo("Source (exact)", p.model.source, {SourceModel::point, SourceModel::beam},
              source_name,
              "point: one source at z0 under the entry point (the paper)\n"
              "beam: sources along the refracted ray");
  model_combo("Boundary (exact)", p.model.boundary,
              {BoundaryModel::extrapolated, BoundaryModel::robin}, boundary_name,
              "extrapolated: fluence 0 on R0 + zb (the paper)\n"
              "robin: partial-current condition on R0");
  model_combo("Diffusion (exact)", p.model.diffusion,
              {DiffusionCoefficient::classical, DiffusionCoefficient::grosjean}, diffusion_name,
              "classical: D = 1/(3 sigma_t') (the paper)\n"
              "grosjean: D = (2 sigma_a + sigma_s')/(3 sigma_t'^2), as photon beam diffusion");
  model_combo("Exitance (exact)", p.model.exitance, {Exitance::flux, Exitance::flux_fluence},
              exitance_name,
              "flux: J = -D dPhi/dn (the paper)\n"
              "flux-fluence: (1-2C1)/4 Phi + (1-3C2)/2 J with A from the same\n"
              "Fresnel moments, as photon beam diffusion");
  ImGui::Checkbox("Single scattering (exact)", &p.model.single_scattering);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Add the once-scattered light in the sphere's exact geometry\n"
                      "(pencil beam; not yet under the distant light)");
  draw_renderer_models(p);

  ImGui::Separator();
  int backend_item = p.backend + 1;  // -1 automatic: a GPU the OpenCL probe found, else the CPU
  if (ImGui::Combo("Backend", &backend_item, "Auto\0CPU\0OpenCL\0")) p.backend = backend_item - 1;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Auto: OpenCL on a GPU with fp64 that the probe found, else the CPU");
  ImGui::BeginDisabled(p.backend != 1);
  ImGui::Combo("Precision", &p.precision, "double\0float\0");
  ImGui::SliderInt("Device", &p.device, 0, std::max(0, opencl_devices - 1));
  ImGui::EndDisabled();
  ImGui::SliderFloat("Accuracy (log10)", &p.log10_tolerance, -16.0f, -4.0f, "1e%.0f");
  ImGui::SliderFloat("Exposure (stops)", &p.exposure, -8.0f, 8.0f, "%.1f");
  ImGui::Checkbox("Planar dipole", &p.show_planar);
  ImGui::SameLine();
  ImGui::Checkbox("Log distance", &p.log_distance);
  ImGui::SameLine();
  ImGui::Checkbox("Monte Carlo", &p.monte_carlo);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Keep sampling photons for these parameters (isotropic scattering,\n"
                      "Fresnel boundary): points with standard errors, and a third sphere");

  if (ImGui::Button("Export...")) ImGui::OpenPopup("export");
  if (ImGui::BeginPopup("export")) {
    r.export_figure = ImGui::MenuItem("This plot", "sss-figure.png, .csv, .json");
    ImGui::Separator();
    ImGui::TextDisabled("Figures for these parameters, into sss-figures/ (PNG, CSV, JSON):");
    const bool rgb = p.rgb;
    if (ImGui::MenuItem("paper-profiles: radii 2 to 50 mm", rgb ? "red channel" : nullptr))
      r.named_figure = "paper-profiles";
    if (ImGui::MenuItem("paper-spheres: split sphere at this radius")) r.named_figure = "paper-spheres";
    if (ImGui::MenuItem("curvature-map: exact/dipole over radius and distance"))
      r.named_figure = "curvature-map";
    if (ImGui::MenuItem("radius-threshold", "all [JMLH01] materials")) r.named_figure = "radius-threshold";
    ImGui::EndPopup();
  }
  ImGui::SameLine();
  r.toggle_speed_panel = ImGui::Button("Speed/accuracy (F2)");
  if (!status.error.empty()) {
    ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(255, 110, 90, 255));
    ImGui::TextWrapped("%s", status.error.c_str());
    ImGui::PopStyleColor();
    ImGui::TextDisabled("(showing the last good result)");
  }
  r.changed = p != before;
  return r;
}

}  // namespace sss::ui
