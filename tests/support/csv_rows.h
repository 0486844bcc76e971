// The data rows of the reference CSV files in tests/data: '#' lines skipped, the header
// checked, each row split at commas.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

namespace sss::test {

// Rows after a header that starts with `header`, each with at least `columns` cells (empty
// trailing cells kept); std::runtime_error naming the file when it is missing or malformed.
std::vector<std::vector<std::string>> csv_rows(const std::string& path, const std::string& header,
                                               std::size_t columns);

}  // namespace sss::test
