#include "csv_rows.h"

#include <fstream>
#include <sstream>
#include <stdexcept>

namespace sss::test {

std::vector<std::vector<std::string>> csv_rows(const std::string& path, const std::string& header,
                                               std::size_t columns) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open reference table " + path);
  std::vector<std::vector<std::string>> out;
  bool header_seen = false;
  for (std::string line; std::getline(in, line);) {
    if (line.empty() || line[0] == '#') continue;
    if (!header_seen) {
      if (line.rfind(header, 0) != 0)
        throw std::runtime_error("unexpected header in " + path + ": " + line);
      header_seen = true;
      continue;
    }
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string cell; std::getline(ss, cell, ',');) f.push_back(cell);
    while (f.size() < columns && !line.empty() && line.back() == ',') f.push_back("");
    if (f.size() < columns) throw std::runtime_error("short row in " + path + ": " + line);
    out.push_back(f);
  }
  if (!header_seen) throw std::runtime_error("no header in " + path);
  return out;
}

}  // namespace sss::test
