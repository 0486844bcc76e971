#include "app/figures.h"

#include <imgui.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include "app/figure_export.h"
#include "app/figure_support.h"
#include "curvature_study.h"
#include "gl/sphere_renderer.h"
#include "headless/plot_figure.h"
#include "heatmap.h"
#include "materials.h"
#include "monte_carlo.h"
#include "parameter_error.h"
#include "sphere_profile.h"
#include "sphere_table.h"

namespace sss {
namespace {



// ---- paper-profiles: the paper's plot ---------------------------------------------------

Figure paper_profiles(const FigureRequest& r) {
  const Medium& m = r.paper_medium;
  validate(m);
  for (double radius : r.radii_mm) validate_radius(m, radius);
  const double dmax = r.max_distance_mm > 0 ? r.max_distance_mm : 30.0;
  require_in_range("max-distance", dmax, 0.1, 1e4, "mm");
  const std::vector<double> s = linspace(0, dmax, 601);
  PlotFigure f;
  std::vector<std::vector<double>> columns;
  std::string header = "distance_mm";
  std::ostringstream table;
  const std::vector<double> probe = {1, 2, 5, 10};
  table << "| R₀ (mm) |";
  for (double d : probe) table << " s = " << format_number(d) << " mm |";
  table << " exact below the dipole for |\n|---:|";
  for (std::size_t i = 0; i < probe.size(); ++i) table << "---:|";
  table << "---|\n";
  std::size_t below = 0;
  double min_ratio = INFINITY, min_ratio_radius = 0, min_ratio_s = 0;
  std::size_t compared = 0;
  for (std::size_t k = 0; k < r.radii_mm.size(); ++k) {
    const double radius = r.radii_mm[k];
    std::vector<double> inside;
    for (double d : s)
      if (d <= max_distance_mm(radius)) inside.push_back(d);
    const Profile p = sphere_profile(m, radius, inside);
    ui::PlotSeries exact{"R₀ = " + format_number(radius) + " mm", ui::categorical_colour(k), false, {}, {}};
    ui::PlotSeries dipole{"", ui::categorical_colour(k), true, {}, {}};
    std::vector<double> ce(s.size(), NAN), cd(s.size(), NAN);
    double below_up_to = -1;  // the largest s with exact < dipole
    for (std::size_t i = 0; i < inside.size(); ++i) {
      if (p.significant(i) && p.exact[i] < p.dipole[i]) below_up_to = inside[i], ++below;
      exact.x.push_back(inside[i]);
      dipole.x.push_back(inside[i]);
      exact.y.push_back(p.significant(i) ? p.exact[i] : NAN);
      dipole.y.push_back(p.dipole[i]);
      if (p.significant(i)) ce[i] = p.exact[i];
      cd[i] = p.dipole[i];
      if (p.significant(i)) {
        ++compared;
        const double ratio = p.exact[i] / p.dipole[i];
        if (ratio < min_ratio) min_ratio = ratio, min_ratio_radius = radius, min_ratio_s = inside[i];
      }
    }
    f.series.push_back(exact);
    f.series.push_back(dipole);
    columns.push_back(ce);
    columns.push_back(cd);
    header += ",exact_R" + format_number(radius) + ",dipole_R" + format_number(radius);
    table << "| " << format_number(radius) << " |";
    for (double d : probe) {
      if (d > max_distance_mm(radius)) {
        table << " – |";
        continue;
      }
      const Profile q = sphere_profile(m, radius, {d});
      const double excess = q.exact[0] / q.dipole[0] - 1;
      table << " " << (q.significant(0) ? (excess >= 0 ? "+" : "") + percent(excess) : "unresolved")
            << " |";
    }
    table << " " << (below_up_to < 0 ? std::string("nowhere") : "s ≤ " + format_number(below_up_to) + " mm")
          << " |\n";
  }
  const Profile flat = sphere_profile(m, INFINITY, s);
  f.series.push_back({"half-space (exact = dipole)", IM_COL32(20, 20, 25, 255), false, s, flat.exact});
  columns.push_back(flat.exact);
  header += ",half_space";
  f.title = "Reflectance of spheres against geodesic distance, " + medium_text(m);
  f.caption = "Solid: the exact diffusion solution on the sphere. Dashed, same colour: the dipole "
              "on the sphere. Black: the half-space, where both agree.";
  f.view.log_y = true;
  f.view.y_decades = 7;
  f.view.legend_outside = true;
  f.x_label = "geodesic distance s from the entry point (mm)";
  f.y_label = "R (mm⁻² per unit incident power)";
  Figure out;
  out.image = render_plot_figure(f, r.width, r.height);
  std::ostringstream csv;
  csv << "# paper-profiles: " << medium_text(m)
      << "; exact = exact sphere solution, dipole = the dipole on the sphere, mm^-2 per unit "
         "power; empty where s > pi R0 or exact is below its error estimate\n"
      << header << "\n";
  for (std::size_t i = 0; i < s.size(); ++i) {
    csv << num(s[i], "%.17g");
    for (const auto& c : columns) csv << ',' << (std::isnan(c[i]) ? "" : num(c[i], "%.17g"));
    csv << "\n";
  }
  out.csv = csv.str();
  std::string radii = "[";
  for (double radius : r.radii_mm) radii += (radii.size() > 1 ? ", " : "") + num(radius, "%.17g");
  out.parameters_json = "{\"medium\": " + medium_json(m) + ", \"radii_mm\": " + radii +
                        "], \"max_distance_mm\": " + num(dmax, "%.17g") + "}";
  out.findings = "The exact solution exceeds the dipole at " + std::to_string(compared - below) +
                 " of the " + std::to_string(compared) +
                 " resolved points: the dipole underestimates the reflectance on a sphere, "
                 "the more so the smaller the sphere and the farther from the entry point. " +
                 (below == 0 ? std::string("The dipole is nowhere above the exact solution.")
                             : "The dipole is above the exact solution only close to the entry "
                               "point (smallest exact/dipole " +
                                   num(min_ratio, "%.4f") + ", at R₀ = " +
                                   format_number(min_ratio_radius) + " mm, s = " +
                                   format_number(min_ratio_s) + " mm).") +
                 " Exact over dipole, minus one:\n\n" + table.str();
  return out;
}

// ---- paper-spheres: the paper's Fig. 1 ---------------------------------------------------

Figure paper_spheres(const FigureRequest& r) {
  struct Sphere {
    std::string name;
    std::vector<Medium> rgb;
    SphereTable table;
  };
  std::vector<Sphere> spheres;
  for (const std::string& name : r.sphere_materials) {
    Sphere sp;
    if (name == "custom") {
      sp.name = "custom";
      sp.rgb = r.channels;
    } else {
      const Material* m = find_material(name);
      if (!m) throw ParameterError("material", NAN, material_names(), "");
      sp.name = m->name;
      for (int c = 0; c < 3; ++c) sp.rgb.push_back({m->sigma_s_per_mm[c], m->sigma_a_per_mm[c], m->eta});
    }
    spheres.push_back(sp);
  }
  if (spheres.empty() || spheres.size() > 4)
    throw ParameterError("materials", double(spheres.size()), "[1, 4] spheres", "");
  const int w = r.width, h = r.height;
  const float title_h = 64, caption_h = 56;
  const int n = int(spheres.size());
  const int side = int(std::min((w - 40.0f) / n - 20, h - title_h - caption_h));
  for (Sphere& sp : spheres)
    sp.table = make_sphere_table(sp.rgb, r.sphere_radius_mm, table_samples_for(0.46 * side));
  std::vector<ImVec2> corners;  // top-left of each sphere's square, ImGui pixels
  const float gap = (w - float(n * side)) / float(n + 1);
  for (int i = 0; i < n; ++i) corners.push_back(ImVec2(gap + i * (side + gap), title_h));
  FigureCanvas canvas;
  canvas.dark = true;
  std::string error;
  canvas.under = [&](const gl::Api& gl) {
    gl::SphereRenderer renderer;
    if (!renderer.init(gl, &error)) return;
    for (int i = 0; i < n; ++i) {
      renderer.upload(spheres[i].table);
      renderer.draw(int(corners[i].x), int(h - corners[i].y - side), side, side, r.exposure);
    }
    renderer.destroy();
  };
  Figure out;
  out.image = render_imgui_figure(
      w, h,
      [&] {
        ImGui::TextUnformatted(("Spheres of radius " + format_number(r.sphere_radius_mm) +
                                " mm, a pencil beam entering at the centre: left half exact, "
                                "right half dipole")
                                   .c_str());
        for (int i = 0; i < n; ++i) {
          const ImVec2 size = ImGui::CalcTextSize(spheres[i].name.c_str());
          ImGui::SetCursorPos(ImVec2(corners[i].x + side / 2.0f - size.x / 2, title_h - size.y - 6));
          ImGui::TextUnformatted(spheres[i].name.c_str());
        }
        ImGui::SetCursorPos(ImVec2(18, h - caption_h + 8));
        ImGui::PushStyleColor(ImGuiCol_Text, IM_COL32(170, 170, 180, 255));
        ImGui::TextWrapped("%s",
                           ("Jensen's R_d per channel, Drago adaptive logarithmic tone mapping, "
                            "exposure " + format_number(r.exposure) +
                            " stops, each sphere scaled to its own peak. Coefficients: [JMLH01].")
                               .c_str());
        ImGui::PopStyleColor();
      },
      canvas);
  if (!error.empty()) throw std::runtime_error(error);
  std::ostringstream csv;
  csv << "# paper-spheres: R0 = " << format_number(r.sphere_radius_mm)
      << " mm; Jensen's R_d = albedo' x R (mm^-2) per channel, exact and dipole, on the "
         "table over theta the renderer looks up\ntheta_rad,distance_mm";
  for (const Sphere& sp : spheres)
    for (const char* kind : {"exact", "dipole"})
      for (const char* c : {"r", "g", "b"}) csv << ',' << sp.name << '_' << kind << '_' << c;
  csv << "\n";
  const std::size_t samples = spheres[0].table.samples;
  for (std::size_t i = 0; i < samples; ++i) {
    const double t = double(i) / double(samples - 1), theta = 0.5 * M_PI * t * t;
    csv << num(theta, "%.9g") << ',' << num(theta * r.sphere_radius_mm, "%.9g");
    for (const Sphere& sp : spheres) {
      const std::size_t j = std::min(i, sp.table.samples - 1);  // same sizes: same side
      for (const auto* v : {&sp.table.exact_rgb, &sp.table.dipole_rgb})
        for (int c = 0; c < 3; ++c) csv << ',' << num((*v)[3 * j + c], "%.9g");
    }
    csv << "\n";
  }
  out.csv = csv.str();
  std::string materials = "[";
  for (const Sphere& sp : spheres) materials += (materials.size() > 1 ? ", " : "") + json_string(sp.name);
  out.parameters_json = "{\"materials\": " + materials + "], \"radius_mm\": " +
                        num(r.sphere_radius_mm, "%.17g") + ", \"exposure\": " +
                        num(r.exposure, "%.9g") + "}";
  std::ostringstream f;
  f << "At R₀ = " << format_number(r.sphere_radius_mm) << " mm the exact solution is brighter "
    << "than the dipole away from the entry point; exact/dipole of R_d per channel (r, g, b):\n\n"
    << "| material | s = 2 mm | s = 5 mm | s = 10 mm |\n|---|---|---|---|\n";
  for (const Sphere& sp : spheres) {
    f << "| " << sp.name << " |";
    for (double d : {2.0, 5.0, 10.0}) {
      if (d > max_distance_mm(r.sphere_radius_mm)) {
        f << " – |";
        continue;
      }
      const auto ps = sphere_profiles(sp.rgb, r.sphere_radius_mm, {d});
      f << " ";
      for (int c = 0; c < 3; ++c)
        f << (c ? ", " : "") << (ps[c].significant(0) ? num(ps[c].exact[0] / ps[c].dipole[0], "%.3f") : "unresolved");
      f << " |";
    }
    f << "\n";
  }
  out.findings = f.str();
  return out;
}

// ---- curvature-map: where curvature matters ----------------------------------------------

Figure curvature_map(const FigureRequest& r) {
  const double dmax = r.max_distance_mm > 0 ? r.max_distance_mm : 20.0;
  require_in_range("max-distance", dmax, 0.1, 1e4, "mm");
  if (r.channels.empty() || r.channels.size() > 3)
    throw ParameterError("channels", double(r.channels.size()), "[1, 3]", "");
  for (const Medium& m : r.channels) validate(m);
  const std::vector<double> radii = logspace(1.0, 1000.0, 72);
  const std::vector<double> distances = linspace(0, dmax, 61);
  std::vector<RatioGrid> grids;
  for (const Medium& m : r.channels) grids.push_back(exact_over_dipole_grid(m, radii, distances));
  double min_ratio = INFINITY, max_ratio = 0;
  for (const RatioGrid& g : grids)
    for (double v : g.ratio)
      if (!std::isnan(v)) min_ratio = std::min(min_ratio, v), max_ratio = std::max(max_ratio, v);
  const std::size_t n = grids.size();
  Figure out;
  out.image = render_imgui_figure(r.width, r.height, [&] {
    ImGui::TextUnformatted(("exact / dipole for " + r.channels_name +
                            " over sphere radius and geodesic distance; contours: 1%, 5%, 10% "
                            "and 50% more light than the dipole")
                               .c_str());
    const ImVec2 room = ImGui::GetContentRegionAvail();
    const float panel_w = room.x / float(n);
    const float top = ImGui::GetCursorPosY();
    for (std::size_t c = 0; c < n; ++c) {
      ImGui::SetCursorPos(ImVec2(ImGui::GetStyle().WindowPadding.x + c * panel_w, top));
      ImGui::BeginGroup();
      const Medium& m = r.channels[c];
      ImGui::TextUnformatted(((n == 3 ? std::string(kChannelNames[c]) + ": " : std::string()) +
                              medium_text(m))
                                 .c_str());
      ui::HeatmapGrid grid{radii, distances, grids[c].ratio, true, false};
      ui::HeatmapStyle style;
      style.v_min = 1;
      style.v_max = 10;
      style.log_values = true;
      style.contour_levels = {1.01, 1.05, 1.1, 1.5};
      style.contour_labels = {"1%", "5%", "10%", "50%"};
      style.x_label = "sphere radius R₀ (mm)";
      style.y_label = "geodesic distance s (mm)";
      style.value_label = "exact / dipole";
      style.masked_label = "not shown: s > π R₀, R₀ < 1.01 z₀, or exact below its error bound";
      ImGui::PushID(int(c));
      ui::draw_heatmap("map", grid, style, panel_w - 12, ImGui::GetContentRegionAvail().y);
      ImGui::PopID();
      ImGui::EndGroup();
    }
  });
  std::ostringstream csv;
  csv << "# curvature-map: exact/dipole (the dipole on the sphere) for " << r.channels_name;
  for (std::size_t c = 0; c < n; ++c) csv << "; channel " << c << ": " << medium_text(r.channels[c]);
  csv << "; empty where s > pi R0, R0 < 1.01 z0, or exact is below its error estimate\n"
      << "radius_mm,distance_mm";
  for (std::size_t c = 0; c < n; ++c) csv << ",ratio_" << (n == 3 ? kChannelNames[c] : "mono");
  csv << "\n";
  for (std::size_t id = 0; id < distances.size(); ++id)
    for (std::size_t ir = 0; ir < radii.size(); ++ir) {
      csv << num(radii[ir], "%.17g") << ',' << num(distances[id], "%.17g");
      for (const RatioGrid& g : grids) {
        const double v = g.ratio[id * radii.size() + ir];
        csv << ',' << (std::isnan(v) ? "" : num(v, "%.17g"));
      }
      csv << "\n";
    }
  out.csv = csv.str();
  std::string channels = "[";
  for (const Medium& m : r.channels) channels += (channels.size() > 1 ? ", " : "") + medium_json(m);
  out.parameters_json = "{\"material\": " + json_string(r.channels_name) + ", \"channels\": " +
                        channels + "], \"radius_mm\": [1, 1000], \"max_distance_mm\": " +
                        num(dmax, "%.17g") + "}";
  std::ostringstream f;
  f << "Over the map exact/dipole runs from " << num(min_ratio, "%.4f") << " to "
    << num(max_ratio, "%.3g") << ". The radius below which the dipole is more than 1% and "
    << "5% off at s = 2 mm, per channel:\n\n| channel | 1% | 5% |\n|---|---:|---:|\n";
  for (std::size_t c = 0; c < n; ++c) {
    f << "| " << (n == 3 ? kChannelNames[c] : "mono") << " |";
    for (double fraction : {0.01, 0.05}) {
      const RadiusThreshold t = dipole_threshold_radius(r.channels[c], 2.0, fraction);
      f << " " << (t.kind == RadiusThreshold::Kind::found ? num(t.radius_mm, "%.3g") + " mm"
                   : t.kind == RadiusThreshold::Kind::never ? "never"
                                                            : "> 1e4 mm")
        << " |";
    }
    f << "\n";
  }
  out.findings = f.str();
  return out;
}

// ---- radius-threshold: the paper's conclusion, per material ---------------------------------

Figure radius_threshold(const FigureRequest& r) {
  require_in_range("distance", r.distance_mm, 0.01, 1000.0, "mm");
  require_in_range("fraction", r.fraction, 1e-4, 1.0, "");
  const auto& materials = jensen_materials();
  static const unsigned kRgb[3] = {IM_COL32(214, 39, 40, 255), IM_COL32(44, 160, 44, 255),
                                   IM_COL32(31, 119, 180, 255)};
  PlotFigure f;
  std::ostringstream csv, table;
  csv << "# radius-threshold: the radius below which |exact/dipole - 1| > " << format_number(r.fraction)
      << " at s = " << format_number(r.distance_mm)
      << " mm; kind: found, never (within the fraction on every sphere on which s exists; "
         "radius = the smallest), beyond_range (off even at 1e4 mm)\n"
         "material,channel,sigma_s_per_mm,sigma_a_per_mm,eta,kind,threshold_radius_mm,"
         "smallest_radius_mm,difference_at_smallest\n";
  table << "| material | red (mm) | green (mm) | blue (mm) |\n|---|---:|---:|---:|\n";
  ui::PlotSeries never{"within " + percent(r.fraction) + " on every sphere (drawn at the smallest)",
                       IM_COL32(90, 90, 100, 255), false, {}, {}, false, ui::PlotMarker::triangle};
  std::vector<ui::PlotSeries> found(3);
  for (int c = 0; c < 3; ++c)
    found[c] = {std::string(kChannelNames[c]) + " channel", kRgb[c], false, {}, {}, false,
                ui::PlotMarker::circle};
  for (std::size_t k = 0; k < materials.size(); ++k) {
    const Material& mat = materials[k];
    f.view.x_categories.push_back(mat.name);
    table << "| " << mat.name << " |";
    for (int c = 0; c < 3; ++c) {
      const Medium m{mat.sigma_s_per_mm[c], mat.sigma_a_per_mm[c], mat.eta};
      const RadiusThreshold t = dipole_threshold_radius(m, r.distance_mm, r.fraction);
      const char* kind = t.kind == RadiusThreshold::Kind::found ? "found"
                         : t.kind == RadiusThreshold::Kind::never ? "never"
                                                                  : "beyond_range";
      csv << mat.name << ',' << kChannelNames[c] << ',' << num(m.sigma_s_per_mm, "%.17g") << ','
          << num(m.sigma_a_per_mm, "%.17g") << ',' << num(m.eta, "%.17g") << ',' << kind << ','
          << num(t.radius_mm, "%.9g") << ',' << num(t.smallest_radius_mm, "%.9g") << ','
          << num(t.difference_at_smallest, "%.6g") << "\n";
      const double x = double(k) + 0.18 * (c - 1);
      ui::PlotSeries& target = t.kind == RadiusThreshold::Kind::never ? never : found[c];
      target.x.push_back(x);
      target.y.push_back(t.radius_mm);
      table << " " << (t.kind == RadiusThreshold::Kind::found ? num(t.radius_mm, "%.3g")
                       : t.kind == RadiusThreshold::Kind::never ? "never (≥ " + num(t.radius_mm, "%.2g") + ")"
                                                                : "> 1e4")
            << " |";
    }
    table << "\n";
  }
  for (const ui::PlotSeries& s : found) f.series.push_back(s);
  if (!never.x.empty()) f.series.push_back(never);
  f.title = "The radius below which the dipole is more than " + percent(r.fraction) +
            " off at s = " + format_number(r.distance_mm) + " mm, per [JMLH01] material and channel";
  f.caption = "Above a material's points the dipole is good enough at that distance; below them "
              "curvature matters. |exact/dipole − 1| scanned over 48 radii, bisected to 1e-6.";
  f.view.log_y = true;
  f.view.y_decades = 5;
  f.view.margin = 0.3;
  f.view.legend_outside = true;
  f.x_label = "material";
  f.y_label = "threshold radius R₀ (mm)";
  Figure out;
  out.image = render_plot_figure(f, r.width, r.height);
  out.csv = csv.str();
  out.parameters_json = "{\"distance_mm\": " + num(r.distance_mm, "%.17g") + ", \"fraction\": " +
                        num(r.fraction, "%.17g") + ", \"max_radius_mm\": 10000}";
  out.findings = "Below these radii the dipole is more than " + percent(r.fraction) +
                 " off at s = " + format_number(r.distance_mm) + " mm:\n\n" + table.str();
  return out;
}


// ---- mc-validation: both diffusion models against photon transport ------------------------

Figure mc_validation(const FigureRequest& r) {
  struct Case {
    std::string name;
    Medium m;
    double radius;
  };
  const Material& skin = *find_material("Skin1");
  const Material& marble = *find_material("Marble");
  const std::vector<Case> cases = {
      {"paper, R₀ = 5 mm", {1.0, 0.01, 1.3}, 5.0},
      {"paper, R₀ = 10 mm", {1.0, 0.01, 1.3}, 10.0},
      {"paper, R₀ = 50 mm", {1.0, 0.01, 1.3}, 50.0},
      {"Skin1 red, R₀ = 10 mm", {skin.sigma_s_per_mm[0], skin.sigma_a_per_mm[0], skin.eta}, 10.0},
      {"Marble green, R₀ = 10 mm", {marble.sigma_s_per_mm[1], marble.sigma_a_per_mm[1], marble.eta}, 10.0},
  };
  if (r.mc_photons < 1000 || r.mc_photons > 1'000'000'000)
    throw ParameterError("photons", double(r.mc_photons), "[1e3, 1e9]", "");
  struct Panel {
    std::vector<ui::PlotSeries> top, bottom;
  };
  std::vector<Panel> panels;
  std::ostringstream csv, table;
  csv << "# mc-validation: Monte Carlo (isotropic scattering, Fresnel boundary, " << r.mc_photons
      << " photons per case, seed " << r.seed
      << ") against the exact sphere solution and the dipole on the sphere, as exitance per "
         "unit area per unit incident power (mm^-2), ring averages\n"
         "case,sigma_s_per_mm,sigma_a_per_mm,eta,radius_mm,ring_inner_mm,ring_outer_mm,"
         "mc,mc_stderr,exact,dipole\n";
  table << "| case | rings (s ≥ 2 mm) | exact closer to MC | mean abs(exact/MC − 1) | mean "
           "abs(dipole/MC − 1) | worst abs(exact/MC − 1) | worst abs(dipole/MC − 1) |\n"
           "|---|---:|---:|---:|---:|---:|---:|\n";
  for (const Case& c : cases) {
    McOptions o;
    o.sigma_s_per_mm = c.m.sigma_s_per_mm;
    o.sigma_a_per_mm = c.m.sigma_a_per_mm;
    o.eta = c.m.eta;
    o.radius_mm = c.radius;
    o.photons = r.mc_photons;
    o.seed = r.seed;
    const double d_max = std::min(M_PI * c.radius, 15.0);
    for (int i = 0; i <= 30; ++i) o.ring_edges_mm.push_back(d_max * i / 30.0);
    const McResult mc = mc_estimate(o, mc_run_cpu(o));
    const DiffusionRings d = diffusion_rings(o);
    Panel p;
    ui::PlotSeries pm{"Monte Carlo", IM_COL32(20, 20, 25, 255), false, {}, {}, false, ui::PlotMarker::circle};
    ui::PlotSeries pe{"exact", ui::categorical_colour(0), false, {}, {}};
    ui::PlotSeries pd{"dipole", ui::categorical_colour(3), true, {}, {}};
    ui::PlotSeries re{"exact / MC − 1", ui::categorical_colour(0), false, {}, {}, true, ui::PlotMarker::circle};
    ui::PlotSeries rd{"dipole / MC − 1", ui::categorical_colour(3), true, {}, {}, true, ui::PlotMarker::square};
    std::size_t rings = 0, exact_closer = 0;
    double mean_e = 0, mean_d = 0, worst_e = 0, worst_d = 0;
    for (std::size_t i = 0; i < mc.exitance.size(); ++i) {
      const double s = mc.ring_centre_mm[i], v = mc.exitance[i].value;
      csv << json_string(c.name) << ',' << num(c.m.sigma_s_per_mm, "%.17g") << ','
          << num(c.m.sigma_a_per_mm, "%.17g") << ',' << num(c.m.eta, "%.17g") << ','
          << num(c.radius, "%.17g") << ',' << num(mc.ring_inner_mm[i], "%.9g") << ','
          << num(mc.ring_outer_mm[i], "%.9g") << ',' << num(v, "%.9g") << ','
          << num(mc.exitance[i].standard_error, "%.3g") << ',' << num(d.exact[i], "%.9g") << ','
          << num(d.dipole[i], "%.9g") << "\n";
      if (!(v > 0)) continue;
      pm.x.push_back(s);
      pm.y.push_back(v);
      pm.y_error.push_back(mc.exitance[i].standard_error);
      pe.x.push_back(s);
      pe.y.push_back(d.exact[i]);
      pd.x.push_back(s);
      pd.y.push_back(d.dipole[i]);
      const double de = d.exact[i] / v - 1, dd = d.dipole[i] / v - 1;
      re.x.push_back(s);
      re.y.push_back(100 * de);
      rd.x.push_back(s);
      rd.y.push_back(100 * dd);
      if (s < 2.0) continue;  // within two transport lengths diffusion is not expected to hold
      ++rings;
      exact_closer += std::fabs(de) < std::fabs(dd);
      mean_e += std::fabs(de);
      mean_d += std::fabs(dd);
      worst_e = std::max(worst_e, std::fabs(de));
      worst_d = std::max(worst_d, std::fabs(dd));
    }
    p.top = {pe, pd, pm};
    p.bottom = {re, rd};
    panels.push_back(p);
    table << "| " << c.name << " | " << rings << " | " << exact_closer << " | "
          << percent(mean_e / rings) << " | " << percent(mean_d / rings) << " | "
          << percent(worst_e) << " | " << percent(worst_d) << " |\n";
  }
  Figure out;
  out.image = render_imgui_figure(r.width, r.height, [&] {
    ImGui::TextUnformatted(("Monte Carlo photon transport (" + num(double(r.mc_photons), "%.3g") +
                            " photons per case, isotropic scattering, Fresnel boundary) against "
                            "the exact sphere solution (solid) and the dipole (dashed)")
                               .c_str());
    const ImVec2 room = ImGui::GetContentRegionAvail();
    const float top = ImGui::GetCursorPosY(), w = room.x / float(panels.size());
    for (std::size_t k = 0; k < panels.size(); ++k) {
      ImGui::SetCursorPos(ImVec2(ImGui::GetStyle().WindowPadding.x + k * w, top));
      ImGui::BeginGroup();
      ImGui::TextUnformatted(cases[k].name.c_str());
      ui::PlotView upper, lower;
      upper.light = lower.light = true;
      upper.log_y = true;
      upper.y_decades = 5;
      lower.log_y = false;
      ImGui::PushID(int(k));
      const float h = ImGui::GetContentRegionAvail().y;
      ui::draw_plot("R", panels[k].top, upper, w - 8, h * 0.58f, "s (mm)",
                    k == 0 ? "mm⁻² per unit incident power" : "");
      ui::draw_plot("diff", panels[k].bottom, lower, w - 8, h * 0.40f, "s (mm)",
                    k == 0 ? "model / MC − 1 (%)" : "");
      ImGui::PopID();
      ImGui::EndGroup();
    }
  });
  out.csv = csv.str();
  out.parameters_json = "{\"photons_per_case\": " + std::to_string(r.mc_photons) +
                        ", \"seed\": " + std::to_string(r.seed) +
                        ", \"rings\": 30, \"max_distance_mm\": \"min(pi R0, 15)\"}";
  out.findings = "Two transport lengths or more from the entry point (s ≥ 2 mm), where "
                 "diffusion should hold, how far each model is from the simulation, ring by "
                 "ring:\n\n" +
                 table.str();
  return out;
}

}  // namespace

const std::vector<std::string>& figure_names() {
  static const std::vector<std::string> names = {"paper-profiles", "paper-spheres",
                                                 "curvature-map",  "radius-threshold",
                                                 "mc-validation",  "terminator",
                                                 "lit-spheres",    "preintegrated-lut",
                                                 "model-scoreboard", "environment",
                                                 "beyond-sphere"};
  return names;
}

Figure make_figure(const FigureRequest& r) {
  if (r.width < 320 || r.width > 8192) throw ParameterError("width", r.width, "[320, 8192] pixels", "");
  if (r.height < 240 || r.height > 8192) throw ParameterError("height", r.height, "[240, 8192] pixels", "");
  if (r.name == "paper-profiles") return paper_profiles(r);
  if (r.name == "paper-spheres") return paper_spheres(r);
  if (r.name == "curvature-map") return curvature_map(r);
  if (r.name == "radius-threshold") return radius_threshold(r);
  if (r.name == "mc-validation") return mc_validation(r);
  if (r.name == "terminator") return terminator_figure(r);
  if (r.name == "lit-spheres") return lit_spheres_figure(r);
  if (r.name == "preintegrated-lut") return preintegrated_lut_figure(r);
  if (r.name == "model-scoreboard") return model_scoreboard_figure(r);
  if (r.name == "environment") return environment_figure(r);
  if (r.name == "beyond-sphere") return beyond_sphere_figure(r);
  throw std::invalid_argument("unknown figure '" + r.name + "'");
}

}  // namespace sss
