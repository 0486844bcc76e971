#include "app/view_commands.h"

#include <cmath>
#include <cstdio>

#include "materials.h"
#include "parameter_error.h"
#include "text_quoting.h"

namespace sss {
namespace {

std::string exact_list(const std::vector<double>& v) {  // %.17g: the same doubles back
  std::string s;
  char b[40];
  for (double x : v) {
    std::snprintf(b, sizeof b, "%.17g", x);
    s += (s.empty() ? "" : ",") + std::string(b);
  }
  return s;
}

// The exact model's options beyond the paper's defaults.
std::string model_options(const ui::ExplorerParams& p) {
  std::string c;
  if (p.g != 0) c += " --g " + format_number(p.g);
  if (p.model.source != SourceModel::point) c += std::string(" --source ") + source_name(p.model.source);
  if (p.model.boundary != BoundaryModel::extrapolated) c += std::string(" --boundary ") + boundary_name(p.model.boundary);
  if (p.model.diffusion != DiffusionCoefficient::classical) c += std::string(" --diffusion ") + diffusion_name(p.model.diffusion);
  if (p.model.exitance != Exitance::flux) c += std::string(" --exitance ") + exitance_name(p.model.exitance);
  return c;
}

std::string channel_medium(const ui::ExplorerParams& p, int c) {
  if (p.material >= 0 && p.rgb)
    return std::string(" --material ") + jensen_materials()[p.material].name + " --channel " + "rgb"[c];
  return " --sigma-s " + format_number(p.sigma_s_per_mm[c]) + " --sigma-a " +
         format_number(p.sigma_a_per_mm[c]) + " --eta " + format_number(p.eta);
}

}  // namespace

std::vector<std::string> render_arguments(const ui::ExplorerParams& p) {
  std::vector<std::string> a;
  auto add = [&](std::initializer_list<std::string> words) { a.insert(a.end(), words); };
  if (p.material >= 0 && p.rgb) {
    add({"--material", jensen_materials()[p.material].name});
  } else {
    auto list = [&](const std::array<double, 3>& v) {
      return p.rgb ? format_number(v[0]) + "," + format_number(v[1]) + "," + format_number(v[2]) : format_number(v[0]);
    };
    add({"--sigma-s", list(p.sigma_s_per_mm), "--sigma-a", list(p.sigma_a_per_mm), "--eta", format_number(p.eta)});
  }
  if (p.ellipsoid)
    add({"--shape", "ellipsoid:" + format_number(p.axes_mm[0]) + "," + format_number(p.axes_mm[1]) + "," +
                        format_number(p.axes_mm[2])});
  else
    add({"--radius", p.half_space ? std::string("inf") : format_number(p.radius_mm)});
  if (p.sphere_source == ui::ExplorerParams::distant_light) add({"--light", format_number(p.light_polar_deg)});
  if (p.sphere_source == ui::ExplorerParams::environment_light) {
    add({"--env", p.environment});
    if (p.environment_rotation_deg != 0) add({"--env-rotation", format_number(p.environment_rotation_deg)});
    const char* tones[3] = {"drago", "aces", "linear"};
    if (p.tone_map != 0) add({"--tone", tones[p.tone_map]});
    if (p.specular) add({"--specular", format_number(p.roughness)});
  }
  if (p.right_half && !p.ellipsoid) add({"--right", renderer_column_name(*p.right_half)});
  if (p.exposure != 0) add({"--exposure", format_number(p.exposure)});
  return a;
}

std::vector<ViewCommand> view_commands(const ui::ExplorerParams& p, const ComputeResult* shown) {
  std::vector<ViewCommand> out;
  const std::string radius = p.half_space ? "inf" : format_number(p.radius_mm);
  const std::string tolerance = format_number(std::pow(10.0, double(p.log10_tolerance)));
  std::string models;
  for (RendererColumn c : p.renderer_overlays) models += (models.empty() ? "" : ",") + std::string(renderer_column_name(c));
  const char* names[3] = {"red", "green", "blue"};
  for (int c = 0; c < (p.rgb ? 3 : 1); ++c) {
    std::string cmd = "sss-explorer profile" + channel_medium(p, c) + " --radius " + radius + model_options(p) +
                      (p.model.single_scattering ? " --single-scattering" : "") + " --tolerance " + tolerance;
    if (!models.empty()) cmd += " --models " + models;
    if (shown && !shown->profiles.empty()) cmd += " --distances " + exact_list(shown->profiles[0].distance_mm);
    out.push_back({std::string("profile, ") + (p.rgb ? names[c] : "grey"), cmd});
  }
  if (p.sphere_source == ui::ExplorerParams::distant_light && !p.half_space)
    for (int c = 0; c < (p.rgb ? 3 : 1); ++c) {
      std::string cmd = "sss-explorer lit" + channel_medium(p, c) + " --radius " + radius + model_options(p);
      if (shown && shown->has_lit) cmd += " --angles " + exact_list(shown->lit[0].angle_deg);
      out.push_back({std::string("lit, ") + (p.rgb ? names[c] : "grey"), cmd});
    }
  if (!p.half_space) {
    std::string cmd = "sss-explorer render";
    for (const std::string& word : render_arguments(p)) cmd += " " + shell_quote(word);
    cmd += " --width 512 --height 512 --out sphere.png";
    out.push_back({"render (the sphere; the home view)", cmd});
  }
  return out;
}

}  // namespace sss
