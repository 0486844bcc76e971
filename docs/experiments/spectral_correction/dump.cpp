// Experiment: total Legendre coefficients of beam/robin, pencil (f_m Ubar_m) and lit (units d_m).
#include <cstdio>
#include <cstdlib>
#include <cmath>
#include "medium.h"
#include "sphere/model_series.h"
#include "lighting/lit_beam.h"
using namespace sss;
int main(int argc, char** argv) {
  Medium m; m.sigma_s_per_mm = atof(argv[1]); m.sigma_a_per_mm = atof(argv[2]); m.eta = atof(argv[3]);
  double R = atof(argv[4]); std::size_t M = atoi(argv[5]);
  SphereModel model; model.source = SourceModel::beam; model.boundary = BoundaryModel::robin;
  MediumQuantities q = model_quantities(m, model);
  SurfaceFactors f = surface_factors(q, R, BoundaryModel::robin, M);
  std::vector<double> U = beam_depth_moments(q, R, f.s_surface, M);
  std::vector<double> Q = lit_beam_moments(q, m.eta, R, f.s_surface, M);
  double units = q.albedo * R * R / (4 * M_PI);
  for (std::size_t i = 0; i < M; ++i)
    printf("%zu %.17g %.17g\n", i, f.total[i] * U[i] / (4 * M_PI), units * f.total[i] * Q[i]);
}
