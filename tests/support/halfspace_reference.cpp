#include "halfspace_reference.h"

#include <string>

#include "csv_rows.h"

namespace sss::test {

std::vector<HalfSpaceReflectance> halfspace_reference() {
  std::vector<HalfSpaceReflectance> rows;
  for (const auto& r : csv_rows(std::string(SSS_TEST_DATA_DIR) + "/halfspace_reference.csv",
                                "albedo,eta,total_diffuse_reflectance,uncertainty", 4))
    rows.push_back({std::stod(r[0]), std::stod(r[1]), std::stod(r[2]), std::stod(r[3])});
  return rows;
}

}  // namespace sss::test
