// figure beyond-sphere (issue #23): Skin1 red in ellipsoids 30:10:10 and 30:20:10 mm, the
// pencil beam at the pole and the distant light from it, photon transport against the
// curvature rules a renderer could use (planar, mean curvature, directional curvature), each
// the best sphere model (beam/robin), as rule/MC along the principal directions.
#include <imgui.h>

#include <cmath>
#include <sstream>

#include "app/figure_support.h"
#include "headless/plot_figure.h"
#include "materials.h"
#include "monte_carlo_ellipsoid.h"

namespace sss {

Figure beyond_sphere_figure(const FigureRequest& r) {
  const Medium skin = find_material("Skin1")->channel(0);
  const SphereModel best = preset_model(ModelPreset::best);
  const std::vector<Ellipsoid> shapes = {{30, 10, 10}, {30, 20, 10}};
  const char* const rule_names[3] = {"planar", "mean curvature", "directional"};
  const unsigned rule_colours[3] = {0xff808080u, ui::categorical_colour(0), ui::categorical_colour(1)};
  struct Panel {
    std::string title;
    std::vector<ui::PlotSeries> series;
    bool light;
  };
  std::vector<Panel> panels;
  std::ostringstream csv, table;
  csv << "# beyond-sphere: Skin1 red (" << medium_text(skin) << "), rules from beam/robin, "
      << r.mc_photons << " photons per case, seed " << r.seed << "\n"
         "shape,light,sector_deg,position,mc,mc_stderr,planar,mean,directional\n";
  table << "| shape (mm) | light | rings | planar | mean curvature | directional |\n"
           "|---|---|---:|---:|---:|---:|\n";
  for (const Ellipsoid& e : shapes)
    for (bool light : {false, true}) {
      McEllipsoidOptions o;
      o.walk.sigma_s_per_mm = skin.sigma_s_per_mm;
      o.walk.sigma_a_per_mm = skin.sigma_a_per_mm;
      o.walk.eta = skin.eta;
      o.walk.photons = r.mc_photons;
      o.walk.seed = r.seed;
      o.shape = e;
      if (light) {
        o.walk.light = McLight::directional;
        for (int g = 0; g <= 120; g += 5) o.walk.ring_angles_deg.push_back(g);
        o.walk.ring_width_deg = 4;
        o.sector_deg = {0, 90};
      } else {
        for (int i = 0; i <= 24; ++i) o.walk.ring_edges_mm.push_back(0.5 * i);
        o.sector_deg = {0, 90};
      }
      const McEllipsoidResult mc = mc_ellipsoid_cpu(o);
      const EllipsoidRules rules = ellipsoid_rules(o, best);
      const std::string shape = num(e.a) + ":" + num(e.b) + ":" + num(e.c);
      Panel panel{shape + (light ? ", distant light from the pole's normal" : ", pencil beam at the pole"), {}, light};
      double sum[3] = {}, worst[3] = {};
      std::size_t counted = 0;
      const double start = light ? 0 : 1 / (skin.sigma_s_per_mm + skin.sigma_a_per_mm);
      for (std::size_t k = 0; k < o.sector_deg.size(); ++k) {
        std::vector<ui::PlotSeries> lines(3);
        for (int m = 0; m < 3; ++m) {
          lines[m].label = k == 0 ? std::string(rule_names[m]) : "";
          lines[m].colour = rule_colours[m];
          lines[m].dashed = k == 1;
        }
        ui::PlotSeries band{k == 0 ? "MC ± 1σ (along x solid, along y dashed)" : "", 0xff404040u, false, {}, {}};
        band.line = false;
        band.marker = ui::PlotMarker::circle;
        for (std::size_t i = 0; i < mc.ring_centre_mm.size(); ++i) {
          const McEstimate& v = mc.exitance[k][i];
          const double x = mc.ring_centre_mm[i];
          const double cols[3] = {rules.planar[i], rules.mean[k][i], rules.directional[k][i]};
          csv << shape << ',' << (light ? "directional" : "pencil") << ',' << num(o.sector_deg[k]) << ','
              << num(x) << ',' << num(v.value, "%.9g") << ',' << num(v.standard_error, "%.3g");
          for (double c : cols) csv << ',' << num(c, "%.9g");
          csv << '\n';
          if (!(v.value > 0) || v.standard_error > r.max_rel_stderr * v.value || x < start) continue;
          ++counted;
          band.x.push_back(x);
          band.y.push_back(1);
          band.y_error.push_back(v.standard_error / v.value);
          for (int m = 0; m < 3; ++m) {
            const double q = cols[m] / v.value;
            lines[m].x.push_back(x);
            lines[m].y.push_back(q);
            if (std::isfinite(q)) {
              sum[m] += std::fabs(q - 1);
              worst[m] = std::max(worst[m], std::fabs(q - 1));
            }
          }
        }
        panel.series.push_back(band);
        panel.series.insert(panel.series.end(), lines.begin(), lines.end());
      }
      table << "| " << shape << " | " << (light ? "distant" : "pencil") << " | " << counted << " |";
      for (int m = 0; m < 3; ++m)
        table << " " << num(100 * sum[m] / double(counted), "%.1f") << " / " << num(100 * worst[m], "%.1f") << " |";
      table << "\n";
      panels.push_back(std::move(panel));
    }
  Figure out;
  out.image = render_imgui_figure(r.width, r.height, [&] {
    ImGui::TextUnformatted(("Skin1 red in ellipsoids: each curvature rule (the best sphere model, "
                            "beam/robin) over photon transport along the principal directions (" +
                            num(double(r.mc_photons), "%.3g") + " photons per case)")
                               .c_str());
    const ImVec2 room = ImGui::GetContentRegionAvail();
    const float top = ImGui::GetCursorPosY(), w = room.x / 2, h = room.y / 2;
    for (std::size_t k = 0; k < panels.size(); ++k) {
      ImGui::SetCursorPos(ImVec2(ImGui::GetStyle().WindowPadding.x + (k % 2) * w, top + (k / 2) * h));
      ImGui::BeginGroup();
      ImGui::TextUnformatted(panels[k].title.c_str());
      ui::PlotView view;
      view.light = true;
      view.log_y = false;
      view.hover_x_format = panels[k].light ? "γ = %.4g°" : "s = %.4g mm";
      view.legend_outside = true;
      ImGui::PushID(int(k));
      ui::draw_plot("rules", panels[k].series, view, w - 8, h - ImGui::GetTextLineHeightWithSpacing() - 8,
                    panels[k].light ? "γ, the normal's angle to the light (degrees)" : "section arc length s (mm)",
                    "rule / MC");
      ImGui::PopID();
      ImGui::EndGroup();
    }
  });
  out.csv = csv.str();
  out.parameters_json = "{\"medium\": " + medium_json(skin) + ", \"shapes_mm\": [[30, 10, 10], [30, 20, 10]], "
                        "\"model\": \"beam/robin\", \"photons_per_case\": " + std::to_string(r.mc_photons) +
                        ", \"seed\": " + std::to_string(r.seed) + "}";
  out.findings = "Each rule against photon transport, mean / worst |rule/MC − 1| in percent over the "
                 "rings along both principal directions (pencil from s = 1/σt'; light to γ = 120°) "
                 "where the simulation's relative standard error is below " + num(100 * r.max_rel_stderr) +
                 " %:\n\n" + table.str();
  return out;
}

}  // namespace sss
