// Reader of tests/data/sphere_reference.csv, the 30-digit mpmath reference
// (tests/data/make_sphere_reference.py), shared by the tests and the accuracy report.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "medium.h"
#include "sphere_profile.h"

namespace sss::test {

struct ReferenceCase {
  std::string name;
  Medium medium;
  double radius_mm = 0;
  std::vector<double> distance_mm;
  // exact is NaN where the generator documents it could not resolve the value
  // (tests/data/README.md: paper_R10000 beyond s = 2970 mm, where R < 1e-230).
  std::vector<long double> exact, dipole_sphere, dipole_planar;  // may be below DBL_MIN
  long reference_terms = 0;
  long double peak() const;  // max of the resolved exact values
};

// Cases in file order. Throws std::runtime_error if the file is missing or malformed.
std::vector<ReferenceCase> load_reference(const std::string& path);

std::string default_reference_path();  // SSS_TEST_DATA_DIR/sphere_reference.csv

// The accuracy of one profile against its reference case under issue #2's contract.
struct ReferenceScore {
  double max_relative = 0;          // where reference > 1e-3 peak
  double max_absolute_of_peak = 0;  // elsewhere, |error|/peak
  double worst_error_over_estimate = 0;  // max |error|/exact_error: ≤ 1 means honest
  std::size_t worst_row = 0;        // index of the row with the largest relative error
  std::size_t resolved = 0;         // samples marked significant
  std::size_t unresolved_reference = 0;  // NaN reference rows, scored by the bound below
};

// Upper bound the generator states for the values it leaves as NaN.
constexpr long double kUnresolvedReferenceBound = 1e-230L;

// Scores `profile` (computed at c.distance_mm) against the reference case.
ReferenceScore score_profile(const ReferenceCase& c, const Profile& profile);

}  // namespace sss::test
