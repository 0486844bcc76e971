// The sphere view's toolbar, above the split sphere: its source (the paper's pencil beam
// or a distant light), the framing buttons, and the light's two angles. Edits
// ExplorerParams only; the camera and the framing are the app's.
#pragma once

#include "explorer_params.h"

namespace sss::ui {

struct SphereToolbarResult {
  bool fit_glow = false;      // frame the pencil beam's glow
  bool whole_sphere = false;  // frame the whole sphere
};

// Two rows: the source and the framing; then the light's polar angle and azimuth (light
// mode), or how to drag (pencil beam), so that the sphere keeps its size across modes.
// `glow_fraction`: what "the glow" means, for the tooltip.
SphereToolbarResult draw_sphere_toolbar(ExplorerParams& params, double glow_fraction);

}  // namespace sss::ui
