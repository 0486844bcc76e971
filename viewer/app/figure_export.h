// The figure export: the plot as PNG, its data as CSV with every parameter and unit in
// the header, and a JSON of the parameters with the command that regenerates all three.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "app/explorer_compute.h"
#include "text_quoting.h"

namespace sss {

// Coefficients as a command-line value: "a,b,c" for RGB, "a" for one channel.
std::string coefficient_list(const std::array<double, 3>& values, bool rgb);

// `sss-explorer export ...` for these parameters and window size, writing to `prefix`
// (shell-quoted where needed).
std::string figure_command(const ui::ExplorerParams& params, const std::string& prefix,
                           int window_width, int window_height);

// Writes prefix.png/.csv/.json; returns the three paths; throws std::runtime_error.
// The window size goes into the command; the plot's zoom is not reproduced (the JSON says).
std::vector<std::string> write_figure(const ui::ExplorerParams& params,
                                      const ComputeResult& result,
                                      const std::vector<unsigned char>& plot_rgba, int width,
                                      int height, const std::string& prefix, int window_width,
                                      int window_height);

}  // namespace sss
