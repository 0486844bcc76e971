#include "app/session.h"
#include "app/figure_export.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "materials.h"
#include "parameter_error.h"
#include "png_file.h"
#include "sphere/sphere_model.h"

namespace sss {
namespace {

std::string number(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

}  // namespace

std::string coefficient_list(const std::array<double, 3>& v, bool rgb) {
  return rgb ? format_number(v[0]) + "," + format_number(v[1]) + "," + format_number(v[2])
             : format_number(v[0]);
}

std::string figure_command(const ui::ExplorerParams& p, const std::string& prefix,
                           int window_width, int window_height) {
  const bool preset = p.material >= 0 && p.rgb;  // the preset's values, untouched
  std::string c = preset ? std::string("sss-explorer export --material ") +
                               jensen_materials()[p.material].name
                         : "sss-explorer export --sigma-s " + coefficient_list(p.sigma_s_per_mm, p.rgb) +
                               " --sigma-a " + coefficient_list(p.sigma_a_per_mm, p.rgb) + " --eta " +
                               format_number(p.eta);
  c += " --radius " +
                  (p.half_space ? std::string("inf") : format_number(p.radius_mm)) +
                  " --tolerance " + format_number(std::pow(10.0, p.log10_tolerance)) +
                  " --exposure " + format_number(p.exposure);
  if (p.backend == 1)
    c += " --backend opencl --precision " + std::string(p.precision ? "float" : "double") +
         " --device " + std::to_string(p.device);
  if (p.g != 0) c += " --g " + format_number(p.g);
  if (p.model.source != SourceModel::point || p.model.boundary != BoundaryModel::extrapolated)
    c += std::string(" --source ") + source_name(p.model.source) + " --boundary " +
         boundary_name(p.model.boundary);
  if (p.model.diffusion != DiffusionCoefficient::classical)
    c += std::string(" --diffusion ") + diffusion_name(p.model.diffusion);
  if (p.model.exitance != Exitance::flux)
    c += std::string(" --exitance ") + exitance_name(p.model.exitance);
  if (p.model.single_scattering) c += " --single-scattering";
  if (p.log_distance) c += " --log-distance";
  if (p.show_planar) c += " --planar";
  c += " --width " + std::to_string(window_width) + " --height " + std::to_string(window_height);
  return c + " --out " + shell_quote(prefix);
}

std::vector<std::string> write_figure(const ui::ExplorerParams& p, const ComputeResult& r,
                                      const std::vector<unsigned char>& rgba, int width,
                                      int height, const std::string& prefix, int window_width,
                                      int window_height) {
  const std::string png = prefix + ".png", csv = prefix + ".csv", json = prefix + ".json";
  const std::string command = figure_command(p, prefix, window_width, window_height);
  if (!write_png(png, width, height, rgba)) throw std::runtime_error("cannot write " + png);

  std::ofstream c(csv);
  const char* names[3] = {"r", "g", "b"};
  c << "# sss-explorer figure data: exact diffusion solution on a sphere (arXiv 1010.2623)"
       " beside the dipole [JMLH01]\n";
  c << "# command: " << command << "\n";
  for (std::size_t ch = 0; ch < r.profiles.size(); ++ch) {
    const Profile& pr = r.profiles[ch];
    c << "# channel " << (p.rgb ? names[ch] : "mono") << ": sigma_s="
      << format_number(p.sigma_s_per_mm[ch]) << " mm^-1, sigma_a="
      << format_number(p.sigma_a_per_mm[ch]) << " mm^-1, eta=" << format_number(p.eta)
      << (p.g != 0 ? ", g=" + format_number(p.g) : std::string()) << ", albedo=" << format_number(pr.quantities.albedo) << ", terms=" << pr.terms
      << ", summed on " << pr.summed_on << "\n";
  }
  c << "# radius=" << (p.half_space ? std::string("inf") : format_number(p.radius_mm))
    << " mm; series tolerance " << format_number(std::pow(10.0, p.log10_tolerance))
    << " of the peak\n";
  if (p.model != SphereModel{})
    c << "# model: " << model_label(p.model) << " (" << model_description(p.model) << ")\n";
  c << "# units: distance_mm in mm; reflectances per unit source power in mm^-2 (paper eq. 5);"
       " exact_status_* is below_error where exact does not exceed its error bound\n";
  c << "distance_mm";
  for (std::size_t ch = 0; ch < r.profiles.size(); ++ch) {
    const std::string n = p.rgb ? names[ch] : "mono";
    c << ",exact_" << n << ",exact_error_" << n << ",exact_status_" << n << ",dipole_" << n
      << ",planar_dipole_" << n;
  }
  c << "\n";
  const std::size_t rows = r.profiles.empty() ? 0 : r.profiles[0].distance_mm.size();
  for (std::size_t i = 0; i < rows; ++i) {
    c << number(r.profiles[0].distance_mm[i]);
    for (const Profile& pr : r.profiles)
      c << ',' << number(pr.exact[i]) << ',' << number(pr.exact_error[i]) << ','
        << (pr.significant(i) ? "ok" : "below_error") << ',' << number(pr.dipole[i]) << ','
        << number(pr.planar_dipole[i]);
    c << "\n";
  }
  if (!c) throw std::runtime_error("cannot write " + csv);

  // The JSON is a session (app/session.h): `--session` on screenshot, render and export,
  // and the window's Open, read it back; the command and files are export's own fields.
  std::ofstream j(json);
  j << session_json(p, nullptr,
                    "  \"command\": " + json_string(command) +
                        ",\n  \"reflectance_units\": \"mm^-2 per unit source power\"" +
                        ",\n  \"note\": \"the plot is regenerated at its auto-fitted range; a zoom is not reproduced\"" +
                        ",\n  \"files\": {\"png\": " + json_string(png) + ", \"csv\": " + json_string(csv) + "}");
  if (!j) throw std::runtime_error("cannot write " + json);
  return {png, csv, json};
}

}  // namespace sss
