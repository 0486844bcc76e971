// The controls: σs', σa and radius on logarithmic sliders (Ctrl+click to type), η, mono
// or RGB with linked or separate channels, the [JMLH01] presets, the exact solution's
// source and boundary, the renderer models overlaid on the plots and the one on the
// sphere's right half, backend, precision, accuracy and exposure. Edits ExplorerParams
// only.
#pragma once

#include <string>
#include <vector>

#include "explorer_params.h"

namespace sss::ui {

struct ControlsResult {
  bool changed = false;   // a parameter differs from before the call
  bool dragging = false;  // a slider is being dragged: a fast preview is wanted
  bool export_figure = false;  // the user asked for the figure export
  bool toggle_speed_panel = false;
  std::string named_figure;    // non-empty: `sss-explorer figure NAME` for these parameters
  std::string save_material;   // non-empty: save the medium under this name (issue #24)
};

// `user_materials`: the user's saved media, listed after the [JMLH01] presets (selecting one
// copies its values: a custom medium); `materials_note` shown under the combo (an unreadable
// file).
ControlsResult draw_controls(ExplorerParams& params, const ExplorerStatus& status,
                             int opencl_devices, const std::vector<NamedMedium>& user_materials = {},
                             const std::string& materials_note = "");

}  // namespace sss::ui
