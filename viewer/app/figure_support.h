// What the figures share: number formatting, parameter text and JSON, sample grids, and
// one entry point per figure that lives in a file of its own.
#pragma once

#include <string>
#include <vector>

#include "app/figures.h"
#include "medium.h"

namespace sss {

std::string num(double v, const char* format = "%.6g");
std::string percent(double ratio_minus_one);  // 0.123 -> "12.3%"
std::string medium_json(const Medium& m);
std::string medium_text(const Medium& m);     // "σs' = 1, σa = 0.01 mm⁻¹, η = 1.3"
std::vector<double> linspace(double a, double b, int n);
std::vector<double> logspace(double a, double b, int n);
extern const char* const kChannelNames[3];   // "red", "green", "blue"
// The sRGB transfer function of a linear value in [0, 1] (negative values as 0).
float srgb_encode(double linear);

// The figures in files of their own (viewer/app/figures/).
Figure terminator_figure(const FigureRequest& request);
Figure lit_spheres_figure(const FigureRequest& request);
Figure preintegrated_lut_figure(const FigureRequest& request);
Figure model_scoreboard_figure(const FigureRequest& request);
Figure environment_figure(const FigureRequest& request);
Figure beyond_sphere_figure(const FigureRequest& request);

}  // namespace sss
