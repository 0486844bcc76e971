#include "lit_reference.h"

#include "csv_rows.h"

#include <cmath>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>
#include <stdexcept>

namespace sss::test {
namespace {

double number(const std::string& cell) {
  if (cell.empty() || cell == "nan") return NAN;
  return std::strtod(cell.c_str(), nullptr);
}

// The case a row belongs to, appended on first sight.
template <class Case>
Case& case_named(std::vector<Case>& cases, std::map<std::string, std::size_t>& index,
                 const std::string& name, bool* created) {
  auto [it, inserted] = index.emplace(name, cases.size());
  if (inserted) {
    cases.emplace_back();
    cases.back().name = name;
  }
  *created = inserted;
  return cases[it->second];
}

}  // namespace

std::string default_lit_reference_path() {
  return std::string(SSS_TEST_DATA_DIR) + "/lit_reference.csv";
}

std::string default_lit_mc_reference_path() {
  return std::string(SSS_TEST_DATA_DIR) + "/lit_mc_reference.csv";
}

std::vector<LitReferenceCase> load_lit_reference(const std::string& path) {
  std::vector<LitReferenceCase> cases;
  std::map<std::string, std::size_t> index;
  for (const auto& f : csv_rows(path,
                            "case,sigma_s,sigma_a,eta,radius_mm,angle_deg,exact,dipole,"
                            "chord_dipole,local,est_rel_err",
                            11)) {
    bool created = false;
    LitReferenceCase& c = case_named(cases, index, f[0], &created);
    if (created) {
      c.medium = {number(f[1]), number(f[2]), number(f[3])};
      c.radius_mm = number(f[4]);
    }
    c.angle_deg.push_back(number(f[5]));
    c.exact.push_back(number(f[6]));
    c.dipole.push_back(number(f[7]));
    c.chord_dipole.push_back(number(f[8]));
    c.local.push_back(number(f[9]));
    c.estimated_relative_error.push_back(number(f[10]));
  }
  return cases;
}

std::vector<LitMonteCarloCase> load_lit_mc_reference(const std::string& path) {
  std::vector<LitMonteCarloCase> cases;
  std::map<std::string, std::size_t> index;
  for (const auto& f : csv_rows(path, "case,angle_deg,ring_lo_deg,ring_hi_deg,mc,mc_stderr", 6)) {
    bool created = false;
    LitMonteCarloCase& c = case_named(cases, index, f[0], &created);
    c.angle_deg.push_back(number(f[1]));
    c.ring_lo_deg.push_back(number(f[2]));
    c.ring_hi_deg.push_back(number(f[3]));
    c.mc.push_back(number(f[4]));
    c.mc_stderr.push_back(number(f[5]));
  }
  return cases;
}

}  // namespace sss::test
