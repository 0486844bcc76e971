// figure environment (issue #22): Skin1 red on a sphere under RH01's three environments and a
// sun over a sky, each model against photon transport patch by patch: the paper's exact
// model, the best model (beam/robin), the paper's dipole, the flat surface (`local`) and
// wrap shading, as model/MC against the simulated exitance of each patch of normals.
#include <imgui.h>

#include <cmath>
#include <sstream>

#include "app/figure_support.h"
#include "environment_columns.h"
#include "headless/plot_figure.h"
#include "lighting/environment.h"
#include "materials.h"
#include "monte_carlo_environment.h"

namespace sss {

Figure environment_figure(const FigureRequest& r) {
  const std::vector<std::string> specs = {"rh01:grace", "rh01:eucalyptus", "rh01:stpeters",
                                          "sky:40,30"};
  const Medium skin = find_material("Skin1")->channel(0);
  const double radius = r.sphere_radius_mm;
  constexpr std::size_t kWidth = 16, kHeight = 8;
  const char* const names[5] = {"paper exact", "best (beam/robin)", "dipole", "local", "wrap"};
  const ui::PlotMarker markers[5] = {ui::PlotMarker::circle, ui::PlotMarker::diamond,
                                     ui::PlotMarker::square, ui::PlotMarker::triangle,
                                     ui::PlotMarker::triangle};
  struct Panel {
    std::string title;
    std::vector<ui::PlotSeries> series;
  };
  std::vector<Panel> panels;
  std::ostringstream csv, table;
  csv << "# environment: Skin1 red (" << medium_text(skin) << "), R0 = " << num(radius)
      << " mm, " << kWidth << "x" << kHeight << " patches of normals, " << r.mc_photons
      << " photons per environment, seed " << r.seed
      << "; the diffusion columns averaged over each patch (4x4 sub-pixels)\n"
         "environment,theta_deg,phi_deg,mc,mc_stderr,paper_exact,best,dipole,local,wrap\n";
  table << "| environment | patches | ";
  for (const char* n : names) table << n << " | ";
  table << "\n|---|---:|---:|---:|---:|---:|---:|\n";
  for (const std::string& spec : specs) {
    McEnvironmentOptions o;
    o.walk.sigma_s_per_mm = skin.sigma_s_per_mm;
    o.walk.sigma_a_per_mm = skin.sigma_a_per_mm;
    o.walk.eta = skin.eta;
    o.walk.radius_mm = radius;
    o.walk.photons = r.mc_photons;
    o.walk.seed = r.seed;
    o.environment = parse_environment_spec(spec);
    o.width = kWidth;
    o.height = kHeight;
    const McEnvironmentResult mc = mc_environment_cpu(o);
    LitOptions paper, best;
    best.model = preset_model(ModelPreset::best);
    const EnvironmentMap d = patch_averaged_map(o.environment, 0, lit_zonal_columns(skin, radius, paper, {}),
                                                kWidth, kHeight);
    const EnvironmentMap b = patch_averaged_map(o.environment, 0, lit_zonal_columns(skin, radius, best, {}),
                                                kWidth, kHeight);
    const std::vector<double>* columns[5] = {&d.values[0], &b.values[0], &d.values[1], &d.values[2],
                                             &d.values[3]};
    Panel panel{spec, {}};
    std::vector<ui::PlotSeries> ratio(5);
    ui::PlotSeries band{"MC ± 1σ", 0xff909090u, false, {}, {}};
    band.line = false;
    band.marker = ui::PlotMarker::none;
    double sum[5] = {}, worst[5] = {};
    std::size_t counted = 0;
    for (std::size_t k = 0; k < mc.exitance.size(); ++k) {
      const McEstimate& e = mc.exitance[k];
      csv << spec << ',' << num(mc.theta_deg[k]) << ',' << num(mc.phi_deg[k]) << ','
          << num(e.value, "%.9g") << ',' << num(e.standard_error, "%.3g");
      for (const auto* c : columns) csv << ',' << num((*c)[k], "%.9g");
      csv << '\n';
      if (!(e.value > 0) || e.standard_error > r.max_rel_stderr * e.value) continue;
      ++counted;
      band.x.push_back(e.value);
      band.y.push_back(1);
      band.y_error.push_back(e.standard_error / e.value);
      for (int m = 0; m < 5; ++m) {
        const double q = (*columns[m])[k] / e.value;
        ratio[m].x.push_back(e.value);
        ratio[m].y.push_back(q);
        sum[m] += std::fabs(q - 1);
        worst[m] = std::max(worst[m], std::fabs(q - 1));
      }
    }
    for (int m = 0; m < 5; ++m) {
      ratio[m].label = names[m];
      ratio[m].colour = ui::categorical_colour(m);
      ratio[m].line = false;
      ratio[m].marker = markers[m];
      ratio[m].dashed = m == 4;
    }
    panel.series.push_back(band);
    panel.series.insert(panel.series.end(), ratio.begin(), ratio.end());
    panels.push_back(std::move(panel));
    table << "| " << spec << " | " << counted << " |";
    for (int m = 0; m < 5; ++m)
      table << " " << num(100 * sum[m] / double(counted), "%.1f") << " / "
            << num(100 * worst[m], "%.1f") << " |";
    table << "\n";
  }
  Figure out;
  out.image = render_imgui_figure(r.width, r.height, [&] {
    ImGui::TextUnformatted(("Skin1 red, R0 = " + num(radius) +
                            " mm, under environments: each model over photon transport, patch "
                            "by patch (" + std::to_string(kWidth * kHeight) + " patches of normals, " +
                            num(double(r.mc_photons), "%.3g") + " photons each environment)")
                               .c_str());
    const ImVec2 room = ImGui::GetContentRegionAvail();
    const float top = ImGui::GetCursorPosY(), w = room.x / 2, h = room.y / 2;
    for (std::size_t k = 0; k < panels.size(); ++k) {
      ImGui::SetCursorPos(ImVec2(ImGui::GetStyle().WindowPadding.x + (k % 2) * w, top + (k / 2) * h));
      ImGui::BeginGroup();
      ImGui::TextUnformatted(panels[k].title.c_str());
      ui::PlotView view;
      view.light = true;
      view.log_x = true;
      view.log_y = false;
      view.hover_x_format = "MC = %.4g";
      view.legend_outside = true;  // right of the frame, off the points
      ImGui::PushID(int(k));
      ui::draw_plot("ratio", panels[k].series, view, w - 8, h - ImGui::GetTextLineHeightWithSpacing() - 8,
                    "photon transport exitance (per unit radiance)", "model / MC");
      ImGui::PopID();
      ImGui::EndGroup();
    }
  });
  out.csv = csv.str();
  out.parameters_json = "{\"medium\": " + medium_json(skin) + ", \"radius_mm\": " + num(radius, "%.17g") +
                        ", \"environments\": [\"rh01:grace\", \"rh01:eucalyptus\", "
                        "\"rh01:stpeters\", \"sky:40,30\"], \"patches\": [16, 8], "
                        "\"photons_per_environment\": " + std::to_string(r.mc_photons) +
                        ", \"seed\": " + std::to_string(r.seed) + "}";
  out.findings = "Each model against the environment Monte Carlo, mean / worst |model/MC − 1| "
                 "in percent over the patches where the simulation's relative standard error "
                 "is below " + num(100 * r.max_rel_stderr) + " %:\n\n" + table.str();
  return out;
}

}  // namespace sss
