// The pre-integrated table (core/lighting/preintegrated_lut.h) as files: OpenEXR (linear
// 32-bit float RGB, tinyexr), PNG (16-bit RGB through libpng, scaled by png_scale), CSV,
// and always a JSON beside the table (same stem, .json) with its axes, medium, model,
// normalisation and the command that regenerates it. Images: row 0 of the table is the
// top row, column 0 the left (N·L = −1 side).
#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "lighting/preintegrated_lut.h"

namespace sss {

enum class LutFormat { exr, png, csv };

// By the extension, case-insensitive (.exr, .png, .csv); nullopt for any other.
std::optional<LutFormat> lut_format_for(const std::string& path);
const char* lut_format_name(LutFormat format);

// The JSON's path: the table's with its extension replaced by .json.
std::string lut_json_path(const std::string& table_path);

// What the files say about where the table came from.
struct LutFileInfo {
  std::string command;   // the command line that regenerates the files
  std::string material;  // a Jensen material's name, or empty for explicit coefficients
  double seconds = 0;    // the computation's wall time, for the JSON
};

// PNG: a value v is stored as round(clamp(v/scale, 0, 1)·65535); the scale is the
// table's maximum (1 where it is not positive), so the brightest texel is 65535.
double lut_png_scale(const PreintegratedLut& lut);
std::uint16_t lut_png_code(double value, double scale);

// Each false with *error set when the file cannot be written (three channels needed for
// the images).
bool write_lut_exr(const std::string& path, const PreintegratedLut& lut, std::string* error);
bool write_lut_png(const std::string& path, const PreintegratedLut& lut, double scale,
                   const std::string& comment, std::string* error);
bool write_lut_csv(const std::string& path, const PreintegratedLut& lut,
                   const LutFileInfo& info, std::string* error);
bool write_lut_json(const std::string& path, const std::string& table_path, LutFormat format,
                    const PreintegratedLut& lut, const LutFileInfo& info, std::string* error);

// The table in the format its extension names, then the JSON; the paths written go to
// *written (table first).
bool write_lut_files(const std::string& table_path, const PreintegratedLut& lut,
                     const LutFileInfo& info, std::vector<std::string>* written,
                     std::string* error);

}  // namespace sss
