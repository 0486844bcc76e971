// Reader of tests/data/lit_reference.csv (B(γ)/E0 of the lit sphere by an independent
// light-centred quadrature, tests/data/make_lit_reference.py) and of
// tests/data/lit_mc_reference.csv (an independent numpy photon Monte Carlo of the same
// scene, tests/data/make_lit_mc_reference.py): shared by the tests and the benchmark.
#pragma once

#include <string>
#include <vector>

#include "medium.h"

namespace sss::test {

struct LitReferenceCase {
  std::string name;
  Medium medium;
  double radius_mm = 0;
  std::vector<double> angle_deg;
  // NaN where the generator did not compute a column for this case.
  std::vector<double> exact, dipole, chord_dipole, local;
  std::vector<double> estimated_relative_error;  // the generator's own estimate
};

struct LitMonteCarloCase {
  std::string name;
  std::vector<double> angle_deg, ring_lo_deg, ring_hi_deg, mc, mc_stderr;
};

// Cases in file order; std::runtime_error if the file is missing or malformed.
std::vector<LitReferenceCase> load_lit_reference(const std::string& path);
std::vector<LitMonteCarloCase> load_lit_mc_reference(const std::string& path);

std::string default_lit_reference_path();     // SSS_TEST_DATA_DIR/lit_reference.csv
std::string default_lit_mc_reference_path();  // SSS_TEST_DATA_DIR/lit_mc_reference.csv

}  // namespace sss::test
