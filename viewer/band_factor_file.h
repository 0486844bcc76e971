// `lut --sh L`'s band factors (core/lighting/band_factors.h) as files: CSV (rows
// l,radius_mm,r,g,b) or OpenEXR (width L + 1, one row per curvature, linear float RGB), and
// always a JSON beside it with the axes, the flat β_l(∞), Lambert's Â_l, wrap shading's β_l,
// the ill-conditioned orders and the command. PNG is refused (factors may be negative).
#pragma once

#include <string>
#include <vector>

#include "lighting/band_factors.h"
#include "lut_file.h"

namespace sss {

bool write_band_factor_files(const std::string& table_path, const BandFactors& table,
                             const LutFileInfo& info, std::vector<std::string>* written,
                             std::string* error);

}  // namespace sss
