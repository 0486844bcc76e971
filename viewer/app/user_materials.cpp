#include "app/user_materials.h"

#include <boost/property_tree/json_parser.hpp>
#include <boost/property_tree/ptree.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "parameter_error.h"
#include "text_quoting.h"

namespace sss {

namespace pt = boost::property_tree;

std::string user_materials_path() {
  const char* xdg = std::getenv("XDG_CONFIG_HOME");
  const char* home = std::getenv("HOME");
  const std::string base = xdg && *xdg ? xdg : std::string(home ? home : ".") + "/.config";
  return base + "/sss-explorer/materials.json";
}

UserMaterials load_user_materials(const std::string& path) {
  UserMaterials out;
  out.path = path;
  std::ifstream in(path, std::ios::binary);
  if (!in) return out;  // none saved yet
  try {
    pt::ptree tree;
    pt::read_json(in, tree);
    for (const auto& [key, m] : tree.get_child("materials")) {
      ui::NamedMedium n;
      n.name = m.get<std::string>("name");
      int c = 0;
      for (const auto& [k, v] : m.get_child("sigma_s_per_mm")) n.sigma_s_per_mm.at(c++) = v.get_value<double>();
      c = 0;
      for (const auto& [k, v] : m.get_child("sigma_a_per_mm")) n.sigma_a_per_mm.at(c++) = v.get_value<double>();
      n.eta = m.get<double>("eta");
      for (int k = 0; k < 3; ++k) validate(Medium{n.sigma_s_per_mm[k], n.sigma_a_per_mm[k], n.eta});
      if (n.name.empty()) throw std::runtime_error("a material without a name");
      out.materials.push_back(n);
    }
  } catch (const std::exception& e) {
    out.materials.clear();
    out.error = path + " is not a valid materials file (" + e.what() + "); it is left as it is";
  }
  return out;
}

bool save_user_material(UserMaterials& all, const std::string& name, const ui::ExplorerParams& p,
                        std::string* error) {
  if (!all.error.empty()) return (*error = all.error + ": fix or move it to save"), false;
  if (name.empty()) return (*error = "a material needs a name"), false;
  ui::NamedMedium n{name, p.sigma_s_per_mm, p.sigma_a_per_mm, p.eta};
  if (!p.rgb) n.sigma_s_per_mm.fill(p.sigma_s_per_mm[0]), n.sigma_a_per_mm.fill(p.sigma_a_per_mm[0]);
  bool replaced = false;
  for (ui::NamedMedium& m : all.materials)
    if (m.name == name) m = n, replaced = true;
  if (!replaced) all.materials.push_back(n);
  std::ostringstream j;
  j << "{\n  \"materials\": [";
  for (std::size_t i = 0; i < all.materials.size(); ++i) {
    const ui::NamedMedium& m = all.materials[i];
    auto list = [](const std::array<double, 3>& v) {
      return "[" + format_number(v[0]) + ", " + format_number(v[1]) + ", " + format_number(v[2]) + "]";
    };
    j << (i ? "," : "") << "\n    {\"name\": " << json_string(m.name) << ", \"sigma_s_per_mm\": "
      << list(m.sigma_s_per_mm) << ", \"sigma_a_per_mm\": " << list(m.sigma_a_per_mm)
      << ", \"eta\": " << format_number(m.eta) << "}";
  }
  j << "\n  ]\n}\n";
  std::error_code ec;
  std::filesystem::create_directories(std::filesystem::path(all.path).parent_path(), ec);
  std::ofstream out(all.path, std::ios::binary);
  out << j.str();
  out.close();
  if (!out) return (*error = "cannot write " + all.path), false;
  return true;
}

}  // namespace sss
