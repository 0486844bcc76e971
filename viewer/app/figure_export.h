// The figure export: the plot as PNG, its data as CSV with every parameter and unit in
// the header, and a JSON of the parameters with the command that regenerates all three.
#pragma once

#include <string>
#include <vector>

#include "app/explorer_compute.h"

namespace sss {

// `sss-explorer export ...` for these parameters, writing to `prefix`.
std::string figure_command(const ui::ExplorerParams& params, const std::string& prefix);

// Writes prefix.png/.csv/.json; returns the three paths; throws std::runtime_error.
std::vector<std::string> write_figure(const ui::ExplorerParams& params,
                                      const ComputeResult& result,
                                      const std::vector<unsigned char>& plot_rgba, int width,
                                      int height, const std::string& prefix);

}  // namespace sss
