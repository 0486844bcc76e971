#include "explorer_params.h"

#include <algorithm>

namespace sss::ui {

bool ExplorerParams::operator==(const ExplorerParams& o) const {
  return material == o.material && rgb == o.rgb && linked == o.linked &&
         sigma_s_per_mm == o.sigma_s_per_mm && sigma_a_per_mm == o.sigma_a_per_mm &&
         eta == o.eta && g == o.g && radius_mm == o.radius_mm && half_space == o.half_space &&
         backend == o.backend && precision == o.precision && device == o.device &&
         log10_tolerance == o.log10_tolerance && model == o.model &&
         renderer_overlays == o.renderer_overlays && right_half == o.right_half &&
         exposure == o.exposure &&
         show_planar == o.show_planar && log_distance == o.log_distance &&
         monte_carlo == o.monte_carlo && sphere_source == o.sphere_source &&
         light_polar_deg == o.light_polar_deg && light_azimuth_deg == o.light_azimuth_deg &&
         log_terminator == o.log_terminator && environment == o.environment &&
         environment_rotation_deg == o.environment_rotation_deg && tone_map == o.tone_map &&
         specular == o.specular && roughness == o.roughness && ellipsoid == o.ellipsoid &&
         axes_mm == o.axes_mm;
}

bool ExplorerParams::same_computation(const ExplorerParams& o) const {
  ExplorerParams a = *this;
  a.exposure = o.exposure;
  a.monte_carlo = o.monte_carlo;  // sampled on its own thread, beside the curves
  a.sphere_source = o.sphere_source;
  a.light_polar_deg = o.light_polar_deg;
  a.light_azimuth_deg = o.light_azimuth_deg;
  a.log_terminator = o.log_terminator;
  a.environment_rotation_deg = o.environment_rotation_deg;
  a.tone_map = o.tone_map;
  a.specular = o.specular;
  a.roughness = o.roughness;
  if (sphere_source != environment_light && o.sphere_source != environment_light)
    a.environment = o.environment;  // only the environment view computes it
  return a == o;
}

bool ExplorerParams::same_physics(const ExplorerParams& o) const {
  ExplorerParams a = *this;
  a.renderer_overlays = o.renderer_overlays;
  a.right_half = o.right_half;
  a.environment = o.environment;  // the environment's part is recomputed on its own
  a.ellipsoid = o.ellipsoid;      // and so is the shape's
  a.axes_mm = o.axes_mm;
  return a.same_computation(o);
}

const std::vector<RendererColumn>& all_renderer_columns() {
  static const std::vector<RendererColumn> all = renderer_columns(all_renderer_models());
  return all;
}

bool overlaid(const ExplorerParams& p, RendererColumn c) {
  const auto& v = p.renderer_overlays;
  return std::find(v.begin(), v.end(), c) != v.end();
}

void set_overlaid(ExplorerParams& p, RendererColumn c, bool on) {
  std::vector<RendererColumn> out;
  for (RendererColumn k : all_renderer_columns())
    if (k == c ? on : overlaid(p, k)) out.push_back(k);
  p.renderer_overlays = std::move(out);
}

std::string right_half_name(const ExplorerParams& p) {
  return p.right_half ? renderer_column_name(*p.right_half) : "dipole";
}

}  // namespace sss::ui
