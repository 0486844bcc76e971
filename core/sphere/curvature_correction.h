// The curvature correction a renderer applies to its planar profile (issue #23):
//   C(s, κ) = R_sphere(s; R0 = 1/κ) / R_plane(s)
// per channel, the same exact model on the sphere and on the half-space (so C → 1 as
// κ → 0), tabulated over the geodesic distance s and the curvature κ ≥ 0; and the rules that
// pick κ at a surface point with principal curvatures κ1, κ2 for the direction φ from the
// entry to the exit (φ from κ1's principal direction):
//   mean         κ = H = (κ1 + κ2)/2
//   directional  κ(φ) = κ1 cos²φ + κ2 sin²φ (Euler's normal curvature)
// Concave points (κ < 0: the inside of a cavity) are a different boundary-value problem and
// are refused, not extrapolated.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "medium.h"
#include "sphere/sphere_model.h"

namespace sss {

enum class CurvatureRule { mean, directional };
const char* curvature_rule_name(CurvatureRule r);  // "mean", "directional"
// The curvature a rule feeds the table; throws ParameterError when it is negative.
double rule_curvature(CurvatureRule rule, double kappa1, double kappa2, double phi_rad);

struct CurvatureTableSpec {
  SphereModel model;
  std::size_t distances = 64, curvatures = 33;
  double max_distance_mm = 20;
  double max_curvature_per_mm = 0.2;  // at most 1/(1.01 z0) of every channel
};

struct CurvatureTable {
  CurvatureTableSpec spec;
  std::vector<Medium> channels;
  std::vector<double> distance_mm;      // cell centres: (i + ½) max/N
  std::vector<double> curvature_per_mm;  // j max/(K − 1): row 0 is κ = 0 (C = 1)
  // C at [(j · N + i) · channels + c]; 0 where s > π/κ (beyond the antipode: no such exit
  // point) or the sphere's value is below its error estimate, counted in `undefined`.
  std::vector<double> value;
  std::size_t undefined = 0;
  double at(std::size_t j, std::size_t i, std::size_t c) const {
    return value[(j * spec.distances + i) * channels.size() + c];
  }
};

// Throws ParameterError naming the option: sizes in [2, 4096], max distance in (0, 1e3] mm,
// max curvature in (0, 1/(1.01 z0)] of every channel.
CurvatureTable curvature_table(const std::vector<Medium>& channels, const CurvatureTableSpec& spec);

}  // namespace sss
