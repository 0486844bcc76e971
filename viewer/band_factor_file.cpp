#include "band_factor_file.h"

#include <tinyexr.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "parameter_error.h"
#include "text_quoting.h"

namespace sss {
namespace {

std::string number(double v) { return format_number(v); }

std::string list(const std::vector<double>& v) {
  std::string out;
  for (double x : v) out += (out.empty() ? "" : ", ") + number(x);
  return "[" + out + "]";
}

const char* const kMeaning =
    "beta_l(R0)/beta_l(inf): the factor by which band l of the flat surface's response to an "
    "environment changes on a sphere of radius R0, beta_l = 2 pi Int B(t) P_l(t) dt of lit's "
    "column B at gamma = acos t; an engine multiplies its SH irradiance band l (Lambert's A_l "
    "L_lm) by beta_l(inf)/A_l times this factor";

std::string ill_list(const BandFactors& t) {
  std::string out;
  const std::size_t nc = t.channels.size();
  for (int l = 0; l <= t.spec.order; ++l)
    for (std::size_t c = 0; c < nc; ++c)
      if (t.ill_conditioned[l * nc + c])
        out += std::string(out.empty() ? "" : ", ") + "\"" + std::to_string(l) + "rgb"[c % 3] + "\"";
  return "[" + out + "]";
}

bool write_csv(const std::string& path, const BandFactors& t, const LutFileInfo& info) {
  std::ofstream f(path, std::ios::binary);
  f << "# sss-explorer lut --sh: spherical-harmonic band factors of a sphere under an environment\n";
  f << "# command: " << info.command << "\n";
  f << "# model: " << lut_model_name(t.spec.model) << "\n";
  f << "# value: " << kMeaning << "\n";
  f << "# rows: radius_mm as the pre-integrated table's curvature rows (row 0 the flattest), l = 0.."
    << t.spec.order << " within a row\n";
  f << "# ill-conditioned (|beta_l(inf)| < 1e-3 beta_0(inf), written as 0): " << ill_list(t) << "\n";
  const std::size_t nc = t.channels.size();
  f << "l,radius_mm";
  for (std::size_t c = 0; c < nc; ++c) f << ',' << "rgb"[c % 3];
  f << '\n';
  for (std::size_t row = 0; row < t.radius_mm.size(); ++row)
    for (int l = 0; l <= t.spec.order; ++l) {
      f << l << ',' << number(t.radius_mm[row]);
      for (std::size_t c = 0; c < nc; ++c) f << ',' << number(t.at(row, l, c));
      f << '\n';
    }
  f.close();
  return static_cast<bool>(f);
}

bool write_exr(const std::string& path, const BandFactors& t, std::string* error) {
  if (t.channels.size() != 3) {
    *error = "an EXR needs three channels (r, g, b)";
    return false;
  }
  const int w = t.spec.order + 1, h = static_cast<int>(t.radius_mm.size());
  std::vector<float> rgb(static_cast<std::size_t>(3 * w * h));
  for (std::size_t k = 0; k < rgb.size(); ++k) rgb[k] = static_cast<float>(t.factor[k]);
  const char* message = nullptr;
  if (SaveEXR(rgb.data(), w, h, 3, 0, path.c_str(), &message) == TINYEXR_SUCCESS) return true;
  *error = "cannot write " + path + (message ? std::string(" (") + message + ")" : "");
  if (message) FreeEXRErrorMessage(message);
  return false;
}

bool write_json(const std::string& path, const std::string& table, const BandFactors& t,
                const LutFileInfo& info) {
  const std::size_t nc = t.channels.size();
  std::ostringstream j;
  j << "{\n  \"command\": " << json_string(info.command) << ",\n  \"table\": "
    << json_string(table) << ",\n  \"model\": \"" << lut_model_name(t.spec.model)
    << "\",\n  \"value\": " << json_string(kMeaning) << ",\n  \"order\": " << t.spec.order
    << ",\n  \"radius_mm\": " << list(t.radius_mm) << ",\n  \"flat_beta\": {";
  for (std::size_t c = 0; c < nc; ++c) {
    std::vector<double> b;
    for (int l = 0; l <= t.spec.order; ++l) b.push_back(t.flat_beta[l * nc + c]);
    j << (c ? ", " : "") << "\"" << "rgb"[c % 3] << "\": " << list(b);
  }
  j << "},\n  \"lambert_beta\": " << list(t.lambert_beta) << ",\n  \"wrap_beta\": "
    << list(t.wrap_beta) << ",\n  \"wrap\": \"energy-conserving wrap shading max(0, t + w)/(1 + w)^2, w = 1/2\""
    << ",\n  \"ill_conditioned\": " << ill_list(t) << ",\n  \"compute_seconds\": "
    << number(info.seconds) << "\n}\n";
  std::ofstream f(path, std::ios::binary);
  f << j.str();
  f.close();
  return static_cast<bool>(f);
}

}  // namespace

bool write_band_factor_files(const std::string& table_path, const BandFactors& t,
                             const LutFileInfo& info, std::vector<std::string>* written,
                             std::string* error) {
  const std::optional<LutFormat> format = lut_format_for(table_path);
  if (!format || *format == LutFormat::png) {
    *error = table_path + ": --sh writes .csv or .exr (band factors may be negative: no PNG)";
    return false;
  }
  const bool ok = *format == LutFormat::csv ? write_csv(table_path, t, info)
                                           : write_exr(table_path, t, error);
  if (!ok) {
    if (error->empty()) *error = "cannot write " + table_path;
    return false;
  }
  const std::string json = lut_json_path(table_path);
  if (!write_json(json, table_path, t, info)) {
    *error = "cannot write " + json;
    return false;
  }
  written->push_back(table_path);
  written->push_back(json);
  return true;
}

}  // namespace sss
