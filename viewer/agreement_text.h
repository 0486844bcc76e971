// What the scene needs (issue #24 item 7), as text the command line's '#' lines and the
// window's status share.
#pragma once

#include <string>
#include <vector>

namespace sss {

// Issue #24 item 7, what the scene needs: for a model column beside `exact` (on the rows
// where exact is above its error), how far along `position` (increasing) it stays within
// 1 %, 5 % and 10 % of exact: "planar_dipole: within 1 % to s = 0.5, 5 % to 2, 10 % to 3.1
// mm". `unit`: " mm" or " deg"; `cost_ms` (< 0: none) is added as the column's cost.
std::string agreement_text(const std::string& name, const std::vector<double>& position,
                           const std::vector<double>& model, const std::vector<double>& exact,
                           const std::vector<double>& exact_error, const char* symbol,
                           const char* unit, double cost_ms = -1);

}  // namespace sss
