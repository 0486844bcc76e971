// figure terminator: the sphere under a distant light, B(γ) exact, dipole, the flat-surface
// value and photon transport, for the paper's medium at four radii and Skin1 in RGB, with
// the colour across the terminator as swatches.
#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <sstream>

#include "app/figure_export.h"
#include "app/figure_support.h"
#include "headless/plot_figure.h"
#include "lighting/distant_light.h"
#include "materials.h"
#include "monte_carlo.h"
#include "parameter_error.h"
#include "plot.h"

namespace sss {
namespace {

constexpr double kRingWidthDeg = 4;   // MC rings [a − 2°, a + 2°]
constexpr double kRingStepDeg = 5;    // ring centres 0, 5, …, 180
const double kSwatchAngles[] = {0, 30, 60, 75, 85, 90, 95, 100, 110, 120, 135, 150, 180};

struct Simulated {
  McResult mc;
  DiffusionRings rings;
};

Simulated simulate(const Medium& m, double radius, const FigureRequest& r) {
  McOptions o;
  o.sigma_s_per_mm = m.sigma_s_per_mm;
  o.sigma_a_per_mm = m.sigma_a_per_mm;
  o.eta = m.eta;
  o.radius_mm = radius;
  o.light = McLight::directional;
  o.ring_angles_deg = linspace(0, 180, int(180 / kRingStepDeg) + 1);
  o.ring_width_deg = kRingWidthDeg;
  o.photons = r.mc_photons;
  o.seed = r.seed;
  return {mc_estimate(o, mc_run_cpu(o)), diffusion_rings(o)};
}

// Curves at every degree plus the table's samples around the terminator.
std::vector<double> curve_angles(const std::vector<Medium>& media, double radius) {
  return lit_table_angles_deg(media, radius, 181);
}

// A swatch's colour: the linear RGB exitance scaled to its brightest channel (the hue, not
// the brightness, which falls by decades across the terminator).
ImU32 hue_swatch(double r, double g, double b) {
  const double top = std::max({r, g, b});
  if (!(top > 0)) return IM_COL32(0, 0, 0, 255);
  return ImGui::ColorConvertFloat4ToU32(ImVec4(srgb_encode(r / top), srgb_encode(g / top), srgb_encode(b / top), 1));
}

struct Panel {
  std::string title;
  std::vector<ui::PlotSeries> top, bottom;
};

}  // namespace

Figure terminator_figure(const FigureRequest& r) {
  if (r.mc_photons < 1000 || r.mc_photons > 1'000'000'000)
    throw ParameterError("photons", double(r.mc_photons), "[1e3, 1e9]", "");
  const Medium paper = r.paper_medium;
  const std::vector<double> radii = {5, 10, 20, 50};
  const Material& skin = *find_material("Skin1");
  const double skin_radius = 10;
  std::vector<Medium> skin_rgb;
  for (int c = 0; c < 3; ++c) skin_rgb.push_back(skin.channel(c));

  std::ostringstream csv, table;
  csv << "# terminator: a sphere under a distant light; B/E0 (exitance per unit irradiance) "
         "against gamma, the angle between the surface normal and the light. mc: photon "
         "transport (isotropic scattering, sampled Fresnel entry and exit, "
      << r.mc_photons << " photons per case, seed " << r.seed << "), rings of " << kRingWidthDeg
      << " degrees; exact and dipole averaged over the same rings\n"
         "case,channel,sigma_s_per_mm,sigma_a_per_mm,eta,radius_mm,angle_deg,ring_lo_deg,"
         "ring_hi_deg,mc,mc_stderr,exact,dipole\n";
  table << "| case | γ = 10° | 45° | 80° | 90° | 100° | 120° | 150° |\n"
           "|---|---:|---:|---:|---:|---:|---:|---:|\n";
  auto deviation_row = [&](const std::string& name, const Simulated& s) {
    std::string exact_row = "| " + name + ", exact/MC − 1", dipole_row = "| " + name + ", dipole/MC − 1";
    for (double a : {10.0, 45.0, 80.0, 90.0, 100.0, 120.0, 150.0}) {
      const std::size_t i = std::size_t(std::lround(a / kRingStepDeg));
      const double v = s.mc.exitance[i].value;
      // The simulation's own standard error, relative, beside each deviation.
      const std::string noise = v > 0 ? " (±" + percent(s.mc.exitance[i].standard_error / v) + ")" : "";
      exact_row += " | " + (v > 0 ? percent(s.rings.exact[i] / v - 1) + noise : "no photons");
      dipole_row += " | " + (v > 0 ? percent(s.rings.dipole[i] / v - 1) + noise : "no photons");
    }
    table << exact_row << " |\n" << dipole_row << " |\n";
  };
  auto write_csv = [&](const std::string& name, const char* channel, const Medium& m,
                       double radius, const Simulated& s) {
    for (std::size_t i = 0; i < s.mc.exitance.size(); ++i)
      csv << json_string(name) << ',' << channel << ',' << num(m.sigma_s_per_mm, "%.17g") << ','
          << num(m.sigma_a_per_mm, "%.17g") << ',' << num(m.eta, "%.17g") << ','
          << num(radius, "%.17g") << ',' << num(s.mc.ring_angle_deg[i], "%.6g") << ','
          << num(s.mc.ring_inner_mm[i] / radius * 180 / M_PI, "%.6g") << ','
          << num(s.mc.ring_outer_mm[i] / radius * 180 / M_PI, "%.6g") << ','
          << num(s.mc.exitance[i].value, "%.9g") << ','
          << num(s.mc.exitance[i].standard_error, "%.3g") << ',' << num(s.rings.exact[i], "%.9g")
          << ',' << num(s.rings.dipole[i], "%.9g") << '\n';
  };
  auto mc_points = [&](const Simulated& s, unsigned colour, ui::PlotSeries& model_e,
                       ui::PlotSeries& model_d, const char* label) {
    ui::PlotSeries pm{label, colour, false, {}, {}, false, ui::PlotMarker::circle};
    for (std::size_t i = 0; i < s.mc.exitance.size(); ++i) {
      const double v = s.mc.exitance[i].value;
      if (!(v > 0)) continue;
      pm.x.push_back(s.mc.ring_angle_deg[i]);
      pm.y.push_back(v);
      pm.y_error.push_back(s.mc.exitance[i].standard_error);
      // The differences only where the simulation resolves the ring to 10 %.
      if (s.mc.exitance[i].standard_error > 0.1 * v) continue;
      model_e.x.push_back(s.mc.ring_angle_deg[i]);
      model_e.y.push_back(100 * (s.rings.exact[i] / v - 1));
      model_d.x.push_back(s.mc.ring_angle_deg[i]);
      model_d.y.push_back(100 * (s.rings.dipole[i] / v - 1));
    }
    return pm;
  };

  std::vector<Panel> panels;
  for (double radius : radii) {
    const std::vector<double> angles = curve_angles({paper}, radius);
    const LitProfile p = lit_profile(paper, radius, angles);
    const Simulated s = simulate(paper, radius, r);
    const std::string name = "paper, R₀ = " + format_number(radius) + " mm";
    write_csv(name, "mono", paper, radius, s);
    deviation_row(name, s);
    Panel panel{name, {}, {}};
    panel.top.push_back({"exact", ui::categorical_colour(0), false, angles, p.exact});
    panel.top.push_back({"dipole", ui::categorical_colour(3), true, angles, p.dipole});
    panel.top.push_back({"local (flat)", IM_COL32(130, 130, 130, 255), true, angles, p.local});
    ui::PlotSeries re{"exact / MC − 1", ui::categorical_colour(0), false, {}, {}, true, ui::PlotMarker::circle};
    ui::PlotSeries rd{"dipole / MC − 1", ui::categorical_colour(3), true, {}, {}, true, ui::PlotMarker::square};
    panel.top.push_back(mc_points(s, IM_COL32(20, 20, 25, 255), re, rd, "Monte Carlo"));
    panel.bottom = {re, rd};
    panels.push_back(panel);
  }
  // Skin1 in RGB: the channels' curves, and their colour across the terminator.
  const std::vector<double> skin_angles = curve_angles(skin_rgb, skin_radius);
  const std::vector<LitProfile> skin_lit = lit_profiles(skin_rgb, skin_radius, skin_angles);
  const std::vector<double> swatch_angles(std::begin(kSwatchAngles), std::end(kSwatchAngles));
  const std::vector<LitProfile> swatch_lit = lit_profiles(skin_rgb, skin_radius, swatch_angles);
  static const ImU32 kRgb[3] = {IM_COL32(214, 39, 40, 255), IM_COL32(44, 160, 44, 255),
                                IM_COL32(31, 119, 180, 255)};
  Panel skin_panel{"Skin1 RGB, R₀ = 10 mm", {}, {}};
  std::vector<Simulated> skin_mc;
  for (int c = 0; c < 3; ++c) {
    skin_mc.push_back(simulate(skin_rgb[c], skin_radius, r));
    const std::string name = "Skin1 " + std::string(kChannelNames[c]) + ", R₀ = 10 mm";
    write_csv("Skin1, R₀ = 10 mm", kChannelNames[c], skin_rgb[c], skin_radius, skin_mc.back());
    deviation_row(name, skin_mc.back());
    skin_panel.top.push_back({std::string(kChannelNames[c]) + " exact", kRgb[c], false,
                              skin_angles, skin_lit[c].exact});
    skin_panel.top.push_back({"", kRgb[c], true, skin_angles, skin_lit[c].dipole});
    ui::PlotSeries re{"", kRgb[c], false, {}, {}, true, ui::PlotMarker::circle};
    ui::PlotSeries rd{"", kRgb[c], true, {}, {}, true, ui::PlotMarker::square};
    ui::PlotSeries pm = mc_points(skin_mc.back(), kRgb[c], re, rd, "");
    pm.marker = ui::PlotMarker::diamond;
    skin_panel.top.push_back(pm);
    skin_panel.bottom.push_back(re);
    skin_panel.bottom.push_back(rd);
  }
  panels.push_back(skin_panel);

  // Swatches: exact, dipole and Monte Carlo hue at each angle.
  struct SwatchRow {
    const char* label;
    std::vector<ImU32> colour;
  };
  std::vector<SwatchRow> swatches = {{"exact", {}}, {"dipole", {}}, {"Monte Carlo", {}}};
  for (std::size_t i = 0; i < swatch_angles.size(); ++i) {
    swatches[0].colour.push_back(
        hue_swatch(swatch_lit[0].exact[i], swatch_lit[1].exact[i], swatch_lit[2].exact[i]));
    swatches[1].colour.push_back(
        hue_swatch(swatch_lit[0].dipole[i], swatch_lit[1].dipole[i], swatch_lit[2].dipole[i]));
    const std::size_t ring = std::size_t(std::lround(swatch_angles[i] / kRingStepDeg));
    swatches[2].colour.push_back(hue_swatch(skin_mc[0].mc.exitance[ring].value,
                                            skin_mc[1].mc.exitance[ring].value,
                                            skin_mc[2].mc.exitance[ring].value));
  }

  Figure out;
  out.image = render_imgui_figure(r.width, r.height, [&] {
    ImGui::TextUnformatted(
        ("Under a distant light: B/E0 against the angle γ from the light (90°: the "
         "terminator). Exact solid, dipole dashed, flat surface grey, photon transport "
         "points (" + num(double(r.mc_photons), "%.3g") + " photons per case)")
            .c_str());
    const ImVec2 room = ImGui::GetContentRegionAvail();
    const float top = ImGui::GetCursorPosY(), w = room.x / float(panels.size());
    const float swatch_h = 96, plots_h = room.y - swatch_h;
    for (std::size_t k = 0; k < panels.size(); ++k) {
      ImGui::SetCursorPos(ImVec2(ImGui::GetStyle().WindowPadding.x + k * w, top));
      ImGui::BeginGroup();
      ImGui::TextUnformatted(panels[k].title.c_str());
      ui::PlotView upper, lower;
      upper.light = lower.light = true;
      upper.log_y = true;
      upper.y_decades = 4;
      lower.log_y = false;
      upper.hover_x_format = lower.hover_x_format = "γ = %.4g°";
      ImGui::PushID(int(k));
      const float h = plots_h - ImGui::GetTextLineHeightWithSpacing() - 8;
      ui::draw_plot("B", panels[k].top, upper, w - 8, h * 0.6f, "γ (degrees)",
                    k == 0 ? "B / E0" : "");
      ui::draw_plot("diff", panels[k].bottom, lower, w - 8, h * 0.38f, "γ (degrees)",
                    k == 0 ? "model / MC − 1 (%)" : "");
      ImGui::PopID();
      ImGui::EndGroup();
    }
    // The swatch strip: one column per angle, one row per model.
    ImGui::SetCursorPos(ImVec2(ImGui::GetStyle().WindowPadding.x, top + plots_h));
    ImGui::TextUnformatted("Skin1 at R₀ = 10 mm, the colour across the terminator (each "
                           "swatch scaled to its brightest channel: the hue, not the brightness)");
    ImDrawList* draw = ImGui::GetWindowDrawList();
    const ImVec2 origin = ImGui::GetCursorScreenPos();
    const float label_w = 110, cell = std::min(60.0f, (room.x - label_w) / swatch_angles.size());
    const float row_h = 18;
    for (std::size_t row = 0; row < swatches.size(); ++row) {
      const float y = origin.y + row * (row_h + 2);
      draw->AddText(ImVec2(origin.x, y), IM_COL32(20, 20, 25, 255), swatches[row].label);
      for (std::size_t i = 0; i < swatch_angles.size(); ++i) {
        const float x = origin.x + label_w + i * cell;
        draw->AddRectFilled(ImVec2(x, y), ImVec2(x + cell - 3, y + row_h), swatches[row].colour[i]);
      }
    }
    for (std::size_t i = 0; i < swatch_angles.size(); ++i) {
      const float x = origin.x + label_w + i * cell;
      draw->AddText(ImVec2(x, origin.y + swatches.size() * (row_h + 2)), IM_COL32(20, 20, 25, 255),
                    (num(swatch_angles[i], "%g") + "°").c_str());
    }
  });
  out.csv = csv.str();
  out.parameters_json = "{\"paper_medium\": " + medium_json(paper) +
                        ", \"radii_mm\": [5, 10, 20, 50], \"skin_radius_mm\": 10, "
                        "\"photons_per_case\": " +
                        std::to_string(r.mc_photons) + ", \"seed\": " + std::to_string(r.seed) +
                        ", \"ring_width_deg\": " + num(kRingWidthDeg) + "}";
  out.findings =
      "Each model against photon transport, ring by ring (rings of " + num(kRingWidthDeg) +
      "° around γ; the model averaged over the same ring):\n\n" + table.str();
  return out;
}

}  // namespace sss
