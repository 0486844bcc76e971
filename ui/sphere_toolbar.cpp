#include "sphere_toolbar.h"

#include <imgui.h>

namespace sss::ui {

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
  const bool lit = p.sphere_source == ExplorerParams::distant_light;
  ImGui::SameLine();
  ImGui::BeginDisabled(lit);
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
  } else {
    ImGui::AlignTextToFramePadding();
    ImGui::TextDisabled("drag: orbit, wheel: zoom, double-click: default framing");
  }
  return r;
}

}  // namespace sss::ui
