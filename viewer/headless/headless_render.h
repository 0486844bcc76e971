// Headless renders through OSMesa with the window's renderers.
#pragma once

#include <string>
#include <vector>

#include "shape_table.h"
#include "sphere_table.h"

namespace sss {

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgba;  // top row first
  std::string renderer;             // GL_RENDERER, e.g. llvmpipe
};

// The split sphere alone under the pencil beam, the paper's view (whole sphere). Throws
// std::runtime_error when no GL context can be made.
Image render_sphere_headless(const SphereTable& table, int width, int height, float exposure);

// The split sphere under a distant light `light_polar_deg` from the view direction, tilted
// towards the top of the image: at 90 the top half is lit and the terminator runs along
// the horizontal centre line. Home view, whole sphere.
Image render_lit_sphere_headless(const LitTable& table, int width, int height, float exposure,
                                 double light_polar_deg);

// The split sphere under an environment (issue #22) turned `rotation_deg` about its +z,
// home view, with the tone map and the optional specular layer.
Image render_environment_sphere_headless(const EnvironmentShading& shading, int width, int height,
                                         float exposure, double rotation_deg, int tone_map,
                                         bool specular, double roughness, double eta);

// An ellipsoid (semi-axes in mm) under the pencil beam at its pole or (light_polar_deg
// given, ≥ 0) a distant light that far from the view direction towards the top: left half
// curvature-aware, right half planar (issue #23).
Image render_ellipsoid_headless(const double axes_mm[3], const ShapePencilTable* pencil,
                                const ShapeLitTable* lit, int width, int height, float exposure,
                                double light_polar_deg);

// For the benchmark: `frames` frames of the sphere under the environment, turning between
// frames (a uniform only); the median frame time in ms.
double environment_frame_milliseconds(const EnvironmentShading& shading, int width, int height,
                                      int frames);

// For the benchmark: `frames` frames of the lit sphere (width × height, headless, whole
// sphere), the light's polar angle sweeping 0°..180° between frames — a uniform only, the
// table uploaded once. Each frame ends with glFinish; returns the median frame time in ms.
double lit_frame_milliseconds(const LitTable& table, int width, int height, int frames);

}  // namespace sss
