// The tables an engine would use to shade an ellipsoid with the curvature-aware profile
// (issue #23), for the shape renderer (gl/shape_renderer.h):
// - pencil beam: the planar profile R_plane(s) per channel and the curvature correction
//   C(s, κ) (sphere/curvature_correction.h), at the same cell-centre distances;
// - distant light: B/E0 of the lit sphere over (γ, κ), κ = 0 the flat surface, rows of
//   curvature like Penner's table, so a point looks up its γ and its curvature along the
//   light's gradient.
#pragma once

#include <cstddef>
#include <vector>

#include "medium.h"
#include "monte_carlo_ellipsoid.h"
#include "sphere/curvature_correction.h"
#include "sphere/sphere_model.h"

namespace sss {

struct ShapePencilTable {
  std::size_t distances = 0, curvatures = 0;
  double max_distance_mm = 0, max_curvature_per_mm = 0;
  std::vector<float> plane_rgb;       // distances × 3: α' R_plane(s), cell centres
  std::vector<float> correction_rgb;  // curvatures × distances × 3: C(s, κ)
  double peak_luminance = 0;          // of α' R_plane at the first cell
};
// Throws ParameterError (curvature_table's).
ShapePencilTable make_shape_pencil_table(const std::vector<Medium>& rgb, const SphereModel& model,
                                         double max_distance_mm, double max_curvature_per_mm,
                                         std::size_t distances = 256, std::size_t curvatures = 33);

struct ShapeLitTable {
  std::size_t angles = 0, curvatures = 0;  // γ = i·180/(angles − 1), κ = j·max/(curvatures − 1)
  double max_curvature_per_mm = 0;
  std::vector<float> rgb;                  // curvatures × angles × 3: B/E0
  double peak_luminance = 0;
};
ShapeLitTable make_shape_lit_table(const std::vector<Medium>& rgb, const SphereModel& model,
                                   double max_curvature_per_mm, std::size_t angles = 181,
                                   std::size_t curvatures = 33);

// The tables an ellipsoid (semi-axes in mm) needs, in the ranges its view covers: the
// pencil's to the shortest half section through the pole (at most 30 mm) and the pole's
// larger principal curvature; the light's to the largest normal curvature anywhere on it
// (at an axis tip, p/q² for semi-axes p ≠ q), each with 2 % to spare.
ShapePencilTable ellipsoid_pencil_table(const std::vector<Medium>& rgb, const SphereModel& model,
                                        const Ellipsoid& shape);
ShapeLitTable ellipsoid_lit_table(const std::vector<Medium>& rgb, const SphereModel& model,
                                  const Ellipsoid& shape);

}  // namespace sss
