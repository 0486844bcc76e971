#include "sphere_toolbar.h"

#include <imgui.h>

namespace sss::ui {

namespace {

// The environment: a built-in or a file (typed, taken on Enter), its turn, the tone map and
// the specular layer. Only a new spec asks for a computation; the rest are uniforms.
void draw_environment_controls(ExplorerParams& p) {
  static const char* const kBuiltins[] = {"rh01:grace", "rh01:eucalyptus", "rh01:stpeters",
                                          "sky:40,30",  "sky:70,120",      "uniform"};
  const float third = (ImGui::GetContentRegionAvail().x - 2 * ImGui::GetStyle().ItemSpacing.x) / 3;
  ImGui::SetNextItemWidth(third);
  if (ImGui::BeginCombo("##environment", p.environment.c_str())) {
    for (const char* b : kBuiltins)
      if (ImGui::Selectable(b, p.environment == b)) p.environment = b;
    ImGui::EndCombo();
  }
  ImGui::SameLine();
  static char path[512] = "";
  ImGui::SetNextItemWidth(third);
  if (ImGui::InputTextWithHint("##file", "file.hdr|.exr, Enter", path, sizeof path,
                               ImGuiInputTextFlags_EnterReturnsTrue) &&
      path[0] != '\0')
    p.environment = path;
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("An equirectangular radiance image, +z up, its centre facing the camera;\n"
                      "a bad file shows its message and keeps the last good result");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(third);
  ImGui::SliderFloat("##rotation", &p.environment_rotation_deg, -180.0f, 180.0f, "turn %.0f deg");
  if (ImGui::IsItemHovered()) ImGui::SetTooltip("About the environment's up axis; right-drag turns it too");
  ImGui::SetNextItemWidth(third);
  ImGui::Combo("##tone", &p.tone_map, "tone: Drago\0tone: ACES\0tone: linear\0");
  ImGui::SameLine();
  ImGui::Checkbox("specular", &p.specular);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("GGX with the exact Fresnel of eta: suns exactly, the smooth part at the\n"
                      "mirror direction with the lobe as a band attenuation");
  ImGui::SameLine();
  ImGui::BeginDisabled(!p.specular);
  ImGui::SetNextItemWidth(ImGui::GetContentRegionAvail().x);
  ImGui::SliderFloat("##roughness", &p.roughness, 0.02f, 1.0f, "roughness %.2f");
  ImGui::EndDisabled();
}

}  // namespace

SphereToolbarResult draw_sphere_toolbar(ExplorerParams& p, double glow_fraction) {
  SphereToolbarResult r;
  ImGui::RadioButton("Pencil beam", &p.sphere_source, ExplorerParams::pencil_beam);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("The paper's Fig. 1: a beam entering at the centre along the view");
  ImGui::SameLine();
  ImGui::RadioButton("Distant light", &p.sphere_source, ExplorerParams::distant_light);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("A collimated light far away (PHYSICS.md section 7): B(gamma)/E0,\n"
                      "and the terminator plots beside the profiles");
  ImGui::SameLine();
  ImGui::RadioButton("Environment", &p.sphere_source, ExplorerParams::environment_light);
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Light from everywhere (issue #22): RH01's environments, a sun over a\n"
                      "sky, or an equirectangular .hdr/.exr; the band-factor plot beside");
  const bool lit = p.sphere_source == ExplorerParams::distant_light;
  const bool env = p.sphere_source == ExplorerParams::environment_light;
  ImGui::SameLine();
  ImGui::BeginDisabled(lit || env);
  r.fit_glow = ImGui::SmallButton("Fit the glow");
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("Frame the cap where the glow is above %.0e of its peak", glow_fraction);
  ImGui::EndDisabled();
  ImGui::SameLine();
  r.whole_sphere = ImGui::SmallButton("Whole sphere");

  // The light's angles are uniforms: moving them never asks for a computation.
  if (lit) {
    const float width = (ImGui::GetContentRegionAvail().x - ImGui::GetStyle().ItemSpacing.x) / 2;
    ImGui::SetNextItemWidth(width);
    ImGui::SliderFloat("##polar", &p.light_polar_deg, 0.0f, 180.0f, "light polar %.1f deg");
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("From the home view direction: 0 the light at the camera, 90 grazing,\n"
                        "180 behind the sphere. Right-drag on the sphere moves it too.");
    ImGui::SameLine();
    ImGui::SetNextItemWidth(width);
    ImGui::SliderFloat("##azimuth", &p.light_azimuth_deg, -180.0f, 180.0f, "azimuth %.1f deg");
    if (ImGui::IsItemHovered()) ImGui::SetTooltip("0 towards the top of the home view, 90 right");
  } else if (env) {
    draw_environment_controls(p);
  }
  if (!env) {  // the shape: the sphere, or an ellipsoid under the pencil beam or the light
    ImGui::Checkbox("Ellipsoid", &p.ellipsoid);
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("An ellipsoid seen along its C axis (issue #23): left the planar profile\n"
                        "times the curvature correction at each point's directional curvature,\n"
                        "right the planar profile alone, as an engine would shade it");
    ImGui::BeginDisabled(!p.ellipsoid);
    const char* names[3] = {"##A", "##B", "##C"};
    const char* formats[3] = {"A %.1f mm", "B %.1f mm", "C %.1f mm"};
    for (int k = 0; k < 3; ++k) {
      ImGui::SameLine();
      ImGui::SetNextItemWidth((ImGui::GetContentRegionAvail().x - 2 * ImGui::GetStyle().ItemSpacing.x) /
                              float(3 - k));
      float v = float(p.axes_mm[k]);
      if (ImGui::SliderFloat(names[k], &v, 2.0f, 60.0f, formats[k])) p.axes_mm[k] = v;
    }
    ImGui::EndDisabled();
  } else {
    ImGui::AlignTextToFramePadding();
    ImGui::TextDisabled("drag: orbit, wheel: zoom, double-click: default framing");
  }
  return r;
}

}  // namespace sss::ui
