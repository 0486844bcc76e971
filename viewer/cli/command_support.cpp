#include "command_support.h"

#include <charconv>

#include <cstdio>
#include <fstream>
#include <sstream>

#include "arguments.h"
#include "materials.h"
#include "opencl_series.h"
#include "parameter_error.h"
#include "readme_section.h"

namespace sss::cli {

int channel_index(const std::string& c) {
  if (c == "r" || c == "R") return 0;
  if (c == "g" || c == "G") return 1;
  if (c == "b" || c == "B") return 2;
  throw UsageError("--channel: '" + c + "' is not one of r, g, b");
}

ResolvedMedium resolve_medium(const Arguments& a) {
  ResolvedMedium r;
  bool have_s = false, have_a = false;
  if (const auto name = a.text("material")) {
    const Material* m = find_material(*name);
    if (!m)
      throw UsageError("--material: unknown material '" + *name + "' (known: " +
                       material_names() + ")");
    const std::string channel = a.text("channel").value_or("r");
    r.medium = m->channel(channel_index(channel));
    r.material_note = std::string(m->name) + " channel " + channel;
    have_s = have_a = true;
  } else if (a.has("channel")) {
    throw UsageError("--channel needs --material");
  }
  if (const auto v = a.number("sigma-s")) r.medium.sigma_s_per_mm = *v, have_s = true;
  if (const auto v = a.number("sigma-a")) r.medium.sigma_a_per_mm = *v, have_a = true;
  if (const auto v = a.number("eta")) r.medium.eta = *v;
  if (const auto v = a.number("g")) r.medium.g = *v;
  if (!have_s) throw UsageError("missing --sigma-s (or --material)");
  if (!have_a) throw UsageError("missing --sigma-a (or --material)");
  const auto radius = a.number("radius");
  if (!radius) throw UsageError("missing --radius");
  r.radius_mm = *radius;
  validate(r.medium);
  validate_radius(r.medium, r.radius_mm);
  return r;
}

ResolvedBackend resolve_backend(const Arguments& a) {
  ResolvedBackend r;
  r.backend = a.text("backend").value_or("cpu");
  if (r.backend != "cpu" && r.backend != "opencl")
    throw UsageError("--backend: '" + r.backend + "' is not one of cpu, opencl");
  r.precision = a.text("precision").value_or("double");
  if (r.precision != "double" && r.precision != "float")
    throw UsageError("--precision: '" + r.precision + "' is not one of double, float");
  if (r.backend == "cpu" && r.precision != "double")
    throw UsageError("--precision float needs --backend opencl (the CPU path is double)");
  if (r.backend == "cpu" && a.has("device"))
    throw UsageError("--device needs --backend opencl");
  if (const auto d = a.integer("device")) {
    if (*d < 0 || *d > 1000) throw ParameterError("device", double(*d), "[0, 1000]", "");
    r.device = static_cast<int>(*d);
  }
  return r;
}

SphereModel resolve_model(const Arguments& a) {
  SphereModel m;
  if (const auto name = a.text("source")) {
    const auto s = source_from_name(*name);
    if (!s) throw UsageError("--source: '" + *name + "' is not one of point, beam");
    m.source = *s;
  }
  if (const auto name = a.text("boundary")) {
    const auto b = boundary_from_name(*name);
    if (!b) throw UsageError("--boundary: '" + *name + "' is not one of extrapolated, robin");
    m.boundary = *b;
  }
  m.single_scattering = a.has("single-scattering");
  if (const auto name = a.text("diffusion")) {
    if (*name == "grosjean")
      m.diffusion = DiffusionCoefficient::grosjean;
    else if (*name != "classical")
      throw UsageError("--diffusion: '" + *name + "' is not one of classical, grosjean");
  }
  if (const auto name = a.text("exitance")) {
    if (*name == "flux-fluence")
      m.exitance = Exitance::flux_fluence;
    else if (*name != "flux")
      throw UsageError("--exitance: '" + *name + "' is not one of flux, flux-fluence");
  }
  return m;
}

std::vector<RendererColumn> resolve_renderer_columns(const Arguments& a) {
  const auto list = a.text("models");
  if (!list) return {};
  std::vector<RendererModel> models;
  std::string names;
  for (RendererModel m : all_renderer_models())
    names += std::string(names.empty() ? "" : ", ") + renderer_model_name(m);
  std::size_t begin = 0;
  for (;;) {
    const std::size_t end = list->find(',', begin);
    const std::string name = list->substr(begin, end == std::string::npos ? end : end - begin);
    if (name == "all") {
      for (RendererModel m : all_renderer_models()) models.push_back(m);
    } else if (const auto m = renderer_model_from_name(name)) {
      models.push_back(*m);
    } else {
      throw UsageError("--models: '" + name + "' is not one of " + names + ", all");
    }
    if (end == std::string::npos) break;
    begin = end + 1;
  }
  return renderer_columns(models);
}

void write_renderer_lines(const std::vector<RendererColumn>& columns, std::ostream& out) {
  for (RendererColumn c : columns)
    out << "# column " << renderer_column_name(c) << ": " << renderer_column_description(c)
        << "\n";
}

void write_model_line(const SphereModel& m, std::ostream& out) {
  out << "# model: " << model_label(m) << " (" << model_description(m) << ")\n";
}

void write_medium_lines(const ResolvedMedium& r, const MediumQuantities& q, std::ostream& out) {
  out << "# medium: " << to_string(r.medium);
  if (!r.material_note.empty()) out << " (" << r.material_note << ")";
  out << "; radius=" << format_number(r.radius_mm) << " mm\n";
  out << "# derived: sigma_t=" << format_number(q.sigma_t_per_mm)
      << " mm^-1, albedo=" << format_number(q.albedo)
      << ", D=" << format_number(q.diffusion_mm)
      << " mm, sigma_tr=" << format_number(q.sigma_tr_per_mm)
      << " mm^-1, z0=" << format_number(q.z0_mm) << " mm, Fdr=" << format_number(q.fresnel_diffuse)
      << ", A=" << format_number(q.mismatch) << ", zb=" << format_number(q.zb_mm) << " mm\n";
}

int write_output(const std::string& command, const std::string& text, std::ostream& out,
                 std::ostream& err) {
  out << text;
  out.flush();
  if (out) return 0;
  err << "sss-explorer " << command << ": cannot write the output\n";
  return 1;
}

char* put_csv_number(char* at, double v) {
  return std::to_chars(at, at + kCsvNumberMax, v).ptr;
}

std::string csv_number(double v) {
  char buffer[kCsvNumberMax];
  return std::string(buffer, put_csv_number(buffer, v));
}

std::string option_for(const std::string& parameter) {
  if (parameter == "sigma_s") return "--sigma-s";
  if (parameter == "sigma_a") return "--sigma-a";
  if (parameter == "distance") return "--distances";
  if (parameter == "angle") return "--angles";
  return "--" + parameter;  // eta, radius, tolerance, samples, max-distance
}

void rewrite_readme_section(const std::string& readme, const std::string& name,
                            const std::string& body) {
  std::ifstream in(readme);
  if (!in) throw UsageError("--readme: cannot read '" + readme + "'");
  std::stringstream all;
  all << in.rdbuf();
  std::string text = all.str();
  if (!replace_readme_section(text, name, body))
    throw UsageError("--readme: no <!-- " + name + ":begin/end --> markers in " + readme);
  std::ofstream(readme) << text;
}

std::unique_ptr<SeriesSummer> choose_summer(const std::string& command, const std::string& backend,
                                            const std::string& precision, int device,
                                            std::ostream& err) {
  if (backend != "opencl") return nullptr;
  OpenClOptions o;
  o.device = device;
  o.precision = precision;
  o.log = &err;
  std::string why;
  auto summer = make_opencl_summer(o, &why);
  if (!summer)
    err << "sss-explorer " << command << ": OpenCL unavailable: " << why
        << "; falling back to the CPU path (double)\n";
  return summer;
}

int guarded(const std::string& command, std::ostream& err, const std::function<int()>& body) {
  try {
    return body();
  } catch (const UsageError& e) {
    err << "sss-explorer " << command << ": " << e.what() << "\n";
  } catch (const ParameterError& e) {
    err << "sss-explorer " << command << ": " << e.what() << " (" << option_for(e.parameter())
        << ")\n";
  } catch (const std::exception& e) {
    err << "sss-explorer " << command << ": " << e.what() << "\n";
    return 1;
  }
  return 2;
}

}  // namespace sss::cli
