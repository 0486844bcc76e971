// figure preintegrated-lut: Penner's pre-integrated skin table for Skin1 made three ways —
// from the exact sphere kernel, from the dipole on the sphere, and as Penner built it (his
// ring integral of the planar profile) — and how far the two approximations are from the
// first, per channel.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/figure_support.h"
#include "headless/plot_figure.h"
#include "heatmap.h"
#include "lighting/preintegrated_lut.h"
#include "materials.h"
#include "parameter_error.h"

namespace sss {
namespace {

constexpr std::size_t kWidth = 64, kHeight = 32;  // N·L × curvature cells

// The table as an image the way a shader reads it, scaled by `scale` (the exact table's
// largest value), u = N·L to the right, curvature upwards.
void draw_table(const PreintegratedLut& t, double scale, float width, float height) {
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float cw = width / float(t.spec.width), ch = height / float(t.spec.height);
  for (std::size_t row = 0; row < t.spec.height; ++row)
    for (std::size_t column = 0; column < t.spec.width; ++column) {
      const float x = origin.x + column * cw, y = origin.y + height - (row + 1) * ch;
      const ImVec4 c(srgb_encode(t.at(row, column, 0) / scale), srgb_encode(t.at(row, column, 1) / scale),
                     srgb_encode(t.at(row, column, 2) / scale), 1);
      draw->AddRectFilled(ImVec2(x, y), ImVec2(x + cw + 0.5f, y + ch + 0.5f),
                          ImGui::ColorConvertFloat4ToU32(c));
    }
  ImGui::Dummy(ImVec2(width, height));
}

}  // namespace

Figure preintegrated_lut_figure(const FigureRequest& r) {
  const Material& skin = *find_material("Skin1");
  std::vector<Medium> rgb;
  for (int c = 0; c < 3; ++c) rgb.push_back(skin.channel(c));
  LutSpec spec;
  spec.width = kWidth;
  spec.height = kHeight;
  std::vector<PreintegratedLut> tables;
  for (LutModel model : {LutModel::exact, LutModel::dipole, LutModel::penner}) {
    spec.model = model;
    tables.push_back(preintegrated_lut(rgb, spec));
  }
  const PreintegratedLut& exact = tables[0];
  const double scale = exact.max_value();
  // model/exact − 1 per cell and channel, where the exact value is at least 1e-3 of the
  // table's largest (the lit contract's "significant"); NaN elsewhere (hatched).
  auto difference = [&](const PreintegratedLut& t, std::size_t channel) {
    ui::HeatmapGrid g{t.n_dot_l, t.curvature_per_mm, {}, false, false};
    for (std::size_t row = 0; row < t.spec.height; ++row)
      for (std::size_t column = 0; column < t.spec.width; ++column) {
        const double e = exact.at(row, column, channel);
        g.values.push_back(e >= 1e-3 * scale ? t.at(row, column, channel) / e - 1 : NAN);
      }
    return g;
  };
  std::ostringstream csv, findings;
  csv << "# preintegrated-lut: Skin1, " << kWidth << " N.L x " << kHeight
      << " curvature cells (centres), radii " << format_number(spec.min_radius_mm) << " to "
      << format_number(spec.max_radius_mm) << " mm; B/E0 per channel for each model\n"
         "n_dot_l,radius_mm,curvature_per_mm";
  for (const char* m : {"exact", "dipole", "penner"})
    for (const char* c : {"r", "g", "b"}) csv << ',' << m << '_' << c;
  csv << "\n";
  for (std::size_t row = 0; row < kHeight; ++row)
    for (std::size_t column = 0; column < kWidth; ++column) {
      csv << num(exact.n_dot_l[column], "%.9g") << ',' << num(exact.radius_mm[row], "%.9g") << ','
          << num(exact.curvature_per_mm[row], "%.9g");
      for (const PreintegratedLut& t : tables)
        for (int c = 0; c < 3; ++c) csv << ',' << num(t.at(row, column, c), "%.9g");
      csv << "\n";
    }
  findings << "Against the table made from the exact kernel, where its value is at least 1e-3 "
              "of the largest: the worst model/exact − 1 per channel, and where it is "
              "(N·L, R₀):\n\n| model | red | green | blue |\n|---|---|---|---|\n";
  for (std::size_t k = 1; k < tables.size(); ++k) {
    findings << "| " << lut_model_name(tables[k].spec.model) << " |";
    for (int c = 0; c < 3; ++c) {
      const ui::HeatmapGrid g = difference(tables[k], c);
      double worst = 0;
      std::size_t at = 0;
      for (std::size_t i = 0; i < g.values.size(); ++i)
        if (std::fabs(g.values[i]) > std::fabs(worst)) worst = g.values[i], at = i;
      findings << " " << percent(worst) << " at (" << num(g.x[at % kWidth], "%.2f") << ", "
               << num(exact.radius_mm[at / kWidth], "%.3g") << " mm) |";
    }
    findings << "\n";
  }
  Figure out;
  out.image = render_imgui_figure(r.width, r.height, [&] {
    ImGui::TextUnformatted("Penner's pre-integrated skin table for Skin1 (x: N·L from −1 to 1; "
                           "y: curvature 1/R₀, flat at the bottom), B/E0, one scale for all three");
    const ImVec2 room = ImGui::GetContentRegionAvail();
    const float top = ImGui::GetCursorPosY(), w = room.x / 3;
    const float image_h = std::min(0.42f * room.y, 0.5f * (w - 16));
    for (std::size_t k = 0; k < tables.size(); ++k) {
      ImGui::SetCursorPos(ImVec2(ImGui::GetStyle().WindowPadding.x + k * w, top));
      ImGui::BeginGroup();
      ImGui::TextUnformatted((std::string("from the ") + (k == 0   ? "exact sphere kernel"
                                                           : k == 1 ? "dipole on the sphere"
                                                                    : "ring integral (Penner)"))
                                 .c_str());
      draw_table(tables[k], scale, w - 16, image_h);
      ImGui::EndGroup();
    }
    const float lower = top + image_h + 2 * ImGui::GetTextLineHeightWithSpacing();
    for (std::size_t k = 1; k < tables.size(); ++k) {
      ImGui::SetCursorPos(ImVec2(ImGui::GetStyle().WindowPadding.x + (k - 1) * 1.5f * w, lower));
      ImGui::BeginGroup();
      ImGui::TextUnformatted((std::string(lut_model_name(tables[k].spec.model)) +
                              " / exact − 1, red channel")
                                 .c_str());
      ui::HeatmapStyle style;
      style.v_min = -0.6;
      style.v_max = 0.6;
      style.contour_levels = {-0.5, -0.1, -0.01, 0.01, 0.1};
      style.contour_labels = {"−50%", "−10%", "−1%", "1%", "10%"};
      style.x_label = "N·L";
      style.y_label = "1/R₀ (mm⁻¹)";
      style.value_label = "model / exact − 1";
      style.masked_label = "exact < 1e-3 of the peak";
      ImGui::PushID(int(k));
      ui::draw_heatmap("difference", difference(tables[k], 0), style, 1.5f * w - 24,
                       room.y - (lower - top) - 2 * ImGui::GetTextLineHeightWithSpacing());
      ImGui::PopID();
      ImGui::EndGroup();
    }
  });
  out.csv = csv.str();
  out.parameters_json = "{\"material\": \"Skin1\", \"width\": " + std::to_string(kWidth) +
                        ", \"height\": " + std::to_string(kHeight) + ", \"min_radius_mm\": " +
                        num(spec.min_radius_mm, "%.17g") + ", \"max_radius_mm\": " +
                        num(spec.max_radius_mm, "%.17g") + "}";
  out.findings = findings.str();
  return out;
}

}  // namespace sss
