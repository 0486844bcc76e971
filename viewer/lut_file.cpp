#include "lut_file.h"

#include <png.h>
#include <tinyexr.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "text_quoting.h"
#include "parameter_error.h"

namespace sss {
namespace {

std::string number(double v) { return format_number(v); }

std::string channel_list(const std::vector<Medium>& channels, double Medium::*field) {
  std::string out;
  for (const Medium& m : channels) out += (out.empty() ? "" : ",") + number(m.*field);
  return out;
}

// The axes in words, shared by the CSV header and the JSON.
std::string n_dot_l_sampling(const PreintegratedLut& lut) {
  return "cell centres: n_dot_l = -1 + (2 i + 1)/" + std::to_string(lut.spec.width) +
         " at column i (0 first, the dark side); texture u = n_dot_l/2 + 1/2";
}

std::string curvature_sampling(const PreintegratedLut& lut) {
  return "uniform in curvature 1/R0, cell centres: 1/R0 = c_min + (j + 1/2)(c_max - c_min)/" +
         std::to_string(lut.spec.height) +
         " at row j, c_min = 1/max_radius, c_max = 1/min_radius; row 0 (first, the top of "
         "an image) is the flattest; texture v = (1/R0 - c_min)/(c_max - c_min)";
}

const char* const kUnits =
    "B/E0: exitance per unit irradiance on a plane facing the light, dimensionless; alpha' "
    "and the entry's exact Fresnel transmittance included, no exit factor (a Lambertian "
    "exit's radiance is B E0/pi)";

std::string describe_medium(const PreintegratedLut& lut, const LutFileInfo& info) {
  return (info.material.empty() ? std::string("custom") : info.material) +
         ": sigma_s=" + channel_list(lut.channels, &Medium::sigma_s_per_mm) +
         " mm^-1, sigma_a=" + channel_list(lut.channels, &Medium::sigma_a_per_mm) +
         " mm^-1, eta=" + number(lut.channels.empty() ? 1.3 : lut.channels[0].eta) +
         (!lut.channels.empty() && lut.channels[0].g != 0 ? ", g=" + number(lut.channels[0].g)
                                                          : std::string());
}

bool fail(std::string* error, const std::string& message) {
  if (error) *error = message;
  return false;
}

bool need_rgb(const PreintegratedLut& lut, std::string* error) {
  return lut.channels.size() == 3 || fail(error, "an image table needs three channels (r, g, b)");
}

// libpng reports errors by longjmp: only plain C objects live in this frame. Rows of
// big-endian 16-bit RGB.
bool write_png16(const char* path, int width, int height, png_bytep* rows, const char* comment) {
  FILE* file = std::fopen(path, "wb");
  if (!file) return false;
  png_structp png = png_create_write_struct(PNG_LIBPNG_VER_STRING, nullptr, nullptr, nullptr);
  png_infop info = png ? png_create_info_struct(png) : nullptr;
  if (!png || !info) {
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    return false;
  }
  if (setjmp(png_jmpbuf(png))) {  // a libpng error: nothing after this point is C++
    png_destroy_write_struct(&png, &info);
    std::fclose(file);
    return false;
  }
  png_init_io(png, file);
  png_set_IHDR(png, info, static_cast<png_uint_32>(width), static_cast<png_uint_32>(height), 16,
               PNG_COLOR_TYPE_RGB, PNG_INTERLACE_NONE, PNG_COMPRESSION_TYPE_DEFAULT,
               PNG_FILTER_TYPE_DEFAULT);
  png_text text{};
  text.compression = PNG_TEXT_COMPRESSION_NONE;
  text.key = const_cast<char*>("Comment");
  text.text = const_cast<char*>(comment);
  png_set_text(png, info, &text, 1);
  png_write_info(png, info);
  png_write_image(png, rows);
  png_write_end(png, nullptr);
  png_destroy_write_struct(&png, &info);
  return std::fclose(file) == 0;
}

}  // namespace

std::optional<LutFormat> lut_format_for(const std::string& path) {
  const std::size_t dot = path.rfind('.'), slash = path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return std::nullopt;
  std::string ext = path.substr(dot + 1);
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  for (LutFormat f : {LutFormat::exr, LutFormat::png, LutFormat::csv})
    if (ext == lut_format_name(f)) return f;
  return std::nullopt;
}

const char* lut_format_name(LutFormat format) {
  static const char* const kNames[] = {"exr", "png", "csv"};  // in LutFormat's order
  return kNames[static_cast<int>(format)];
}

std::string lut_json_path(const std::string& table_path) {
  const std::size_t dot = table_path.rfind('.'), slash = table_path.rfind('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash))
    return table_path + ".json";
  return table_path.substr(0, dot) + ".json";
}

double lut_png_scale(const PreintegratedLut& lut) {
  const double m = lut.max_value();
  return m > 0 ? m : 1.0;
}

std::uint16_t lut_png_code(double value, double scale) {
  const double unit = std::clamp(value / scale, 0.0, 1.0);
  if (std::isnan(unit)) return 0;  // clamp passes NaN through
  return static_cast<std::uint16_t>(std::lround(unit * 65535.0));
}

bool write_lut_exr(const std::string& path, const PreintegratedLut& lut, std::string* error) {
  if (!need_rgb(lut, error)) return false;
  const std::vector<float> rgb(lut.value.begin(), lut.value.end());  // interleaved, row 0 first
  const char* message = nullptr;
  const int status = SaveEXR(rgb.data(), static_cast<int>(lut.spec.width),
                             static_cast<int>(lut.spec.height), 3, /*save_as_fp16=*/0,
                             path.c_str(), &message);
  if (status == TINYEXR_SUCCESS) return true;
  const std::string why = message ? message : "error " + std::to_string(status);
  if (message) FreeEXRErrorMessage(message);
  return fail(error, "cannot write " + path + " (" + why + ")");
}

bool write_lut_png(const std::string& path, const PreintegratedLut& lut, double scale,
                   const std::string& comment, std::string* error) {
  if (!need_rgb(lut, error)) return false;
  const std::size_t w = lut.spec.width, h = lut.spec.height;
  std::vector<png_byte> bytes(w * h * 3 * 2);
  for (std::size_t k = 0; k < w * h * 3; ++k) {
    const std::uint16_t code = lut_png_code(lut.value[k], scale);
    bytes[2 * k] = static_cast<png_byte>(code >> 8);
    bytes[2 * k + 1] = static_cast<png_byte>(code & 0xff);
  }
  std::vector<png_bytep> rows(h);
  for (std::size_t j = 0; j < h; ++j) rows[j] = bytes.data() + j * w * 6;
  if (write_png16(path.c_str(), static_cast<int>(w), static_cast<int>(h), rows.data(),
                  comment.c_str()))
    return true;
  return fail(error, "cannot write " + path);
}

bool write_lut_csv(const std::string& path, const PreintegratedLut& lut,
                   const LutFileInfo& info, std::string* error) {
  std::ostringstream csv;
  csv << "# sss-explorer lut: Penner's pre-integrated table (Penner & Borshukov, GPU Pro 2, "
         "2011) of a sphere under a distant light\n";
  csv << "# command: " << info.command << "\n";
  csv << "# material: " << describe_medium(lut, info) << "\n";
  csv << "# model: " << lut_model_name(lut.spec.model) << "\n";
  csv << "# normalisation: " << lut_normalisation(lut.spec.model) << "\n";
  csv << "# units: " << kUnits << "\n";
  csv << "# axes: n_dot_l in [-1, 1], " << lut.spec.width << " " << n_dot_l_sampling(lut)
      << "\n";
  csv << "# axes: radius_mm in [" << number(lut.spec.min_radius_mm) << ", "
      << number(lut.spec.max_radius_mm) << "], " << lut.spec.height << " rows "
      << curvature_sampling(lut) << "; radius_mm = 1/curvature\n";
  csv << "# rows: row 0 first, n_dot_l increasing within a row; tolerance="
      << number(lut.spec.tolerance) << "\n";
  if (lut.below_error > 0)
    csv << "# below error: " << lut.below_error << " cells not above their error estimate (at most "
        << number(lut.max_error()) << ") are written as 0\n";
  csv << "n_dot_l,radius_mm";
  for (std::size_t c = 0; c < lut.channels.size(); ++c)
    csv << ',' << (lut.channels.size() == 3 ? std::string(1, "rgb"[c]) : "c" + std::to_string(c));
  csv << '\n';
  for (std::size_t j = 0; j < lut.spec.height; ++j)
    for (std::size_t i = 0; i < lut.spec.width; ++i) {
      csv << number(lut.n_dot_l[i]) << ',' << number(lut.radius_mm[j]);
      for (std::size_t c = 0; c < lut.channels.size(); ++c) csv << ',' << number(lut.at(j, i, c));
      csv << '\n';
    }
  std::ofstream out(path, std::ios::binary);
  out << csv.str();
  out.close();
  return out ? true : fail(error, "cannot write " + path);
}

bool write_lut_json(const std::string& path, const std::string& table_path, LutFormat format,
                    const PreintegratedLut& lut, const LutFileInfo& info, std::string* error) {
  auto list = [&](double Medium::*field) { return "[" + channel_list(lut.channels, field) + "]"; };
  const LutSpec& s = lut.spec;
  const double max_error = lut.max_error();
  std::ostringstream j;
  j << "{\n  \"command\": " << json_string(info.command) << ",\n"
    << "  \"table\": " << json_string(table_path) << ",\n"
    << "  \"format\": " << json_string(lut_format_name(format)) << ",\n"
    << "  \"model\": " << json_string(lut_model_name(s.model)) << ",\n"
    << "  \"normalisation\": " << json_string(lut_normalisation(s.model)) << ",\n"
    << "  \"units\": " << json_string(kUnits) << ",\n"
    << "  \"reference\": \"Penner & Borshukov, Pre-Integrated Skin Shading, GPU Pro 2, 2011\",\n"
    << "  \"material\": {\"name\": "
    << (info.material.empty() ? std::string("null") : json_string(info.material))
    << ", \"sigma_s_per_mm\": " << list(&Medium::sigma_s_per_mm)
    << ", \"sigma_a_per_mm\": " << list(&Medium::sigma_a_per_mm) << "},\n"
    << "  \"eta\": " << number(lut.channels.empty() ? 1.3 : lut.channels[0].eta) << ",\n"
    << (!lut.channels.empty() && lut.channels[0].g != 0
            ? "  \"g\": " + number(lut.channels[0].g) + ",\n"
            : std::string())
    << "  \"channels\": [\"r\", \"g\", \"b\"],\n"
    << "  \"layout\": \"row-major, row 0 first (the top row of an image), n_dot_l increasing "
       "along a row, channels interleaved\",\n"
    << "  \"axes\": {\n"
    << "    \"n_dot_l\": {\"min\": -1, \"max\": 1, \"count\": " << s.width
    << ", \"first\": " << number(lut.n_dot_l.front()) << ", \"last\": "
    << number(lut.n_dot_l.back()) << ", \"sampling\": " << json_string(n_dot_l_sampling(lut))
    << "},\n"
    << "    \"curvature_per_mm\": {\"min\": " << number(1 / s.max_radius_mm)
    << ", \"max\": " << number(1 / s.min_radius_mm) << ", \"count\": " << s.height
    << ", \"spacing\": \"uniform\", \"first\": " << number(lut.curvature_per_mm.front())
    << ", \"last\": " << number(lut.curvature_per_mm.back())
    << ", \"sampling\": " << json_string(curvature_sampling(lut)) << "},\n"
    << "    \"radius_mm\": {\"min\": " << number(s.min_radius_mm) << ", \"max\": "
    << number(s.max_radius_mm) << ", \"count\": " << s.height
    << ", \"first\": " << number(lut.radius_mm.front())
    << ", \"last\": " << number(lut.radius_mm.back())
    << ", \"spacing\": \"1/curvature (uniform in curvature)\"}\n"
    << "  },\n"
    << "  \"tolerance\": " << number(s.tolerance) << ",\n"
    << "  \"value_max\": " << number(lut.max_value()) << ",\n";
  if (format == LutFormat::png)
    j << "  \"png_scale\": " << number(lut_png_scale(lut)) << ",\n"
      << "  \"png_encoding\": \"16-bit RGB, linear (no gamma): code = round(clamp(value / "
         "png_scale, 0, 1) * 65535), value = code / 65535 * png_scale\",\n";
  if (format == LutFormat::exr)
    j << "  \"exr_encoding\": \"32-bit float RGB, linear, the values as float\",\n";
  if (s.model == LutModel::exact || s.model == LutModel::best)
    j << "  \"exact_below_error_cells\": " << lut.below_error
      << ",\n  \"below_error_cells_written_as\": 0,\n";
  if (s.model != LutModel::dipole)
    j << "  \"max_error_estimate\": " << number(max_error) << ",\n";
  if (!lut.summed_on.empty()) j << "  \"series_summed_on\": " << json_string(lut.summed_on) << ",\n";
  j << "  \"compute_seconds\": " << number(info.seconds) << "\n}\n";
  std::ofstream out(path, std::ios::binary);
  out << j.str();
  out.close();
  return out ? true : fail(error, "cannot write " + path);
}

bool write_lut_files(const std::string& table_path, const PreintegratedLut& lut,
                     const LutFileInfo& info, std::vector<std::string>* written,
                     std::string* error) {
  const std::optional<LutFormat> format = lut_format_for(table_path);
  if (!format) return fail(error, table_path + ": not .exr, .png or .csv");
  bool ok = false;
  switch (*format) {
    case LutFormat::exr: ok = write_lut_exr(table_path, lut, error); break;
    case LutFormat::png:
      ok = write_lut_png(table_path, lut, lut_png_scale(lut),
                         info.command + "; png_scale=" + number(lut_png_scale(lut)), error);
      break;
    case LutFormat::csv: ok = write_lut_csv(table_path, lut, info, error); break;
  }
  if (!ok) return false;
  if (written) written->push_back(table_path);
  const std::string json = lut_json_path(table_path);
  if (!write_lut_json(json, table_path, *format, lut, info, error)) return false;
  if (written) written->push_back(json);
  return true;
}

}  // namespace sss
