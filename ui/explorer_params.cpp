#include "explorer_params.h"

namespace sss::ui {

bool ExplorerParams::operator==(const ExplorerParams& o) const {
  return material == o.material && rgb == o.rgb && linked == o.linked &&
         sigma_s_per_mm == o.sigma_s_per_mm && sigma_a_per_mm == o.sigma_a_per_mm &&
         eta == o.eta && radius_mm == o.radius_mm && half_space == o.half_space &&
         backend == o.backend && precision == o.precision && device == o.device &&
         log10_tolerance == o.log10_tolerance && model == o.model &&
         exposure == o.exposure &&
         show_planar == o.show_planar && log_distance == o.log_distance &&
         monte_carlo == o.monte_carlo && sphere_source == o.sphere_source &&
         light_polar_deg == o.light_polar_deg && light_azimuth_deg == o.light_azimuth_deg &&
         log_terminator == o.log_terminator;
}

bool ExplorerParams::same_computation(const ExplorerParams& o) const {
  ExplorerParams a = *this;
  a.exposure = o.exposure;
  a.monte_carlo = o.monte_carlo;  // sampled on its own thread, beside the curves
  a.sphere_source = o.sphere_source;
  a.light_polar_deg = o.light_polar_deg;
  a.light_azimuth_deg = o.light_azimuth_deg;
  a.log_terminator = o.log_terminator;
  return a == o;
}

}  // namespace sss::ui
