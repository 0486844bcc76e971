// figure lit-spheres: Skin1, Marble and Potato spheres of radius 1 cm under a distant light
// at 0°, 60° and 90° from the view direction, tilted towards the top of the image; left half
// the exact solution, right half the dipole, one tone map per material.
#include <imgui.h>

#include <cmath>
#include <sstream>

#include "app/figure_export.h"
#include "app/figure_support.h"
#include "gl/sphere_renderer.h"
#include "headless/plot_figure.h"
#include "materials.h"
#include "parameter_error.h"
#include "sphere_table.h"

namespace sss {

Figure lit_spheres_figure(const FigureRequest& r) {
  const std::vector<std::string> materials = {"Skin1", "Marble", "Potato"};
  const std::vector<double> light_deg = {0, 60, 90};
  const double radius = r.sphere_radius_mm;
  struct Sphere {
    std::string name;
    std::vector<Medium> rgb;
    std::vector<LitProfile> lit;
    LitTable table;
  };
  std::vector<Sphere> spheres;
  for (const std::string& name : materials) {
    const Material& m = *find_material(name);
    Sphere sp{m.name, {}, {}, {}};
    for (int c = 0; c < 3; ++c) sp.rgb.push_back(m.channel(c));
    sp.lit = lit_profiles(sp.rgb, radius, lit_table_angles_deg(sp.rgb, radius));
    sp.table = make_lit_table(sp.lit);
    spheres.push_back(std::move(sp));
  }
  const int w = r.width, h = r.height;
  const float title_h = 70, row_label_w = 120, caption_h = 56;
  const int rows = int(spheres.size()), columns = int(light_deg.size());
  const int side = int(std::min((w - row_label_w - 20) / columns - 16, (h - title_h - caption_h) / rows - 12));
  auto corner = [&](int row, int column) {  // top-left, ImGui pixels
    const float gap_x = (w - row_label_w - float(columns * side)) / float(columns + 1);
    const float gap_y = (h - title_h - caption_h - float(rows * side)) / float(rows + 1);
    return ImVec2(row_label_w + gap_x + column * (side + gap_x), title_h + gap_y + row * (side + gap_y));
  };
  FigureCanvas canvas;
  canvas.dark = true;
  std::string error;
  canvas.under = [&](const gl::Api& gl) {
    gl::SphereRenderer renderer;
    if (!renderer.init(gl, &error)) return;
    for (int row = 0; row < rows; ++row) {
      renderer.upload(spheres[row].table);
      for (int column = 0; column < columns; ++column) {
        const ImVec2 c = corner(row, column);
        renderer.draw_lit(int(c.x), int(h - c.y - side), side, side, r.exposure, gl::SphereCamera{},
                          gl::light_direction(light_deg[column], 0.0));
      }
    }
    renderer.destroy();
  };
  Figure out;
  out.image = render_imgui_figure(
      w, h,
      [&] {
        ImGui::TextUnformatted(("Spheres of radius " + format_number(radius) +
                                " mm under a distant light, tilted towards the top: left half "
                                "exact, right half dipole")
                                   .c_str());
        for (int column = 0; column < columns; ++column) {
          const std::string label = "light " + format_number(light_deg[column]) + "° from the view";
          const ImVec2 size = ImGui::CalcTextSize(label.c_str());
          ImGui::SetCursorPos(ImVec2(corner(0, column).x + side / 2.0f - size.x / 2, title_h - size.y - 4));
          ImGui::TextUnformatted(label.c_str());
        }
        for (int row = 0; row < rows; ++row) {
          ImGui::SetCursorPos(ImVec2(16, corner(row, 0).y + side / 2.0f));
          ImGui::TextUnformatted(spheres[row].name.c_str());
        }
        ImGui::SetCursorPos(ImVec2(18, h - caption_h + 8));
        ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(170, 170, 180, 255));
        ImGui::TextWrapped("%s", ("B/E0 per channel (α' and the entry's Fresnel transmittance "
                                  "included), Drago adaptive logarithmic tone mapping, exposure " +
                                  format_number(r.exposure) +
                                  " stops, one tone map per material (its brightest value). "
                                  "Coefficients: [JMLH01].")
                                     .c_str());
        ImGui::PopStyleColor();
      },
      canvas);
  if (!error.empty()) throw std::runtime_error(error);

  std::ostringstream csv;
  csv << "# lit-spheres: R0 = " << format_number(radius)
      << " mm; B/E0 per channel, exact and dipole, at the angles gamma from the light the "
         "renderer looks up\nangle_deg";
  for (const Sphere& sp : spheres)
    for (const char* kind : {"exact", "dipole"})
      for (const char* c : {"r", "g", "b"}) csv << ',' << sp.name << '_' << kind << '_' << c;
  csv << "\n";
  // The materials' tables share their angles (they depend on the medium only near 90°):
  // one row per angle of each material's own table.
  std::ostringstream findings;
  findings << "Past the terminator the exact solution keeps far more light than the dipole; "
              "exact/dipole of B per channel (r, g, b):\n\n"
              "| material | γ = 60° | γ = 90° | γ = 120° | γ = 150° |\n|---|---|---|---|---|\n";
  for (const Sphere& sp : spheres) {
    for (std::size_t i = 0; i < sp.table.samples(); ++i) {
      csv << sp.name << "@" << num(sp.table.angle_deg[i], "%.9g");
      for (const Sphere& other : spheres)
        for (const auto* v : {&other.table.exact_rgb, &other.table.dipole_rgb})
          for (int c = 0; c < 3; ++c)
            csv << ',' << (&other == &sp ? num((*v)[3 * i + c], "%.9g") : std::string());
      csv << "\n";
    }
    const auto at = lit_profiles(sp.rgb, radius, {60, 90, 120, 150});
    findings << "| " << sp.name << " |";
    for (int k = 0; k < 4; ++k) {
      findings << " ";
      for (int c = 0; c < 3; ++c)
        findings << (c ? ", " : "")
                 << (at[c].significant(k) ? num(at[c].exact[k] / at[c].dipole[k], "%.2f") : "unresolved");
      findings << " |";
    }
    findings << "\n";
  }
  out.csv = csv.str();
  out.parameters_json = "{\"materials\": [\"Skin1\", \"Marble\", \"Potato\"], \"radius_mm\": " +
                        num(radius, "%.17g") + ", \"light_from_view_deg\": [0, 60, 90], "
                        "\"exposure\": " + num(r.exposure, "%.9g") + "}";
  out.findings = findings.str();
  return out;
}

}  // namespace sss
