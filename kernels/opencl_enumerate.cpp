#include "opencl_enumerate.h"

#include <CL/cl.h>

#include <cstdlib>
#include <sstream>

namespace sss {
namespace {

// A string from clGetDeviceInfo or clGetPlatformInfo; empty when the query fails.
template <class Query, class Object, class Info>
std::string info_string(Query query, Object object, Info what) {
  std::size_t size = 0;
  if (query(object, what, 0, nullptr, &size) != CL_SUCCESS) return {};
  std::string s(size, '\0');
  query(object, what, size, s.data(), nullptr);
  while (!s.empty() && s.back() == '\0') s.pop_back();
  return s;
}

std::string device_string(cl_device_id d, cl_device_info what) {
  return info_string(clGetDeviceInfo, d, what);
}

std::string one_field(std::string s) {
  for (char& c : s)
    if (c == '\t' || c == '\n' || c == '\r') c = ' ';
  return s;
}

std::vector<std::string> split_tabs(const std::string& line) {
  std::vector<std::string> fields;
  std::size_t start = 0;
  while (true) {
    const std::size_t tab = line.find('\t', start);
    fields.push_back(line.substr(start, tab == std::string::npos ? std::string::npos : tab - start));
    if (tab == std::string::npos) return fields;
    start = tab + 1;
  }
}

bool parse_unsigned(const std::string& s, unsigned long* v) {
  if (s.empty() || s.find_first_not_of("0123456789") != std::string::npos || s.size() > 9)
    return false;
  *v = std::strtoul(s.c_str(), nullptr, 10);
  return true;
}

}  // namespace

OpenClEnumeration enumerate_opencl() {
  OpenClEnumeration e;
  cl_uint n_platforms = 0;
  if (clGetPlatformIDs(0, nullptr, &n_platforms) != CL_SUCCESS || n_platforms == 0) {
    e.error = "no OpenCL platform (is an ICD such as pocl-opencl-icd installed?)";
    return e;
  }
  std::vector<cl_platform_id> platforms(n_platforms);
  clGetPlatformIDs(n_platforms, platforms.data(), nullptr);
  for (cl_platform_id p : platforms) {
    const std::string platform = info_string(clGetPlatformInfo, p, CL_PLATFORM_NAME);
    cl_uint n = 0;
    if (clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, 0, nullptr, &n) != CL_SUCCESS || n == 0) continue;
    std::vector<cl_device_id> ids(n);
    if (clGetDeviceIDs(p, CL_DEVICE_TYPE_ALL, n, ids.data(), nullptr) != CL_SUCCESS) continue;
    for (cl_device_id id : ids) {
      OpenClDevice d;
      d.index = static_cast<int>(e.devices.size());
      d.platform = platform;
      d.name = device_string(id, CL_DEVICE_NAME);
      d.version = device_string(id, CL_DEVICE_VERSION);
      cl_device_type type = 0;
      clGetDeviceInfo(id, CL_DEVICE_TYPE, sizeof type, &type, nullptr);
      d.type = type & CL_DEVICE_TYPE_GPU ? "gpu" : type & CL_DEVICE_TYPE_CPU ? "cpu" : "other";
      cl_uint units = 0;
      clGetDeviceInfo(id, CL_DEVICE_MAX_COMPUTE_UNITS, sizeof units, &units, nullptr);
      d.compute_units = units;
      cl_device_fp_config fp64 = 0;
      clGetDeviceInfo(id, CL_DEVICE_DOUBLE_FP_CONFIG, sizeof fp64, &fp64, nullptr);
      d.fp64 = fp64 != 0 || device_string(id, CL_DEVICE_EXTENSIONS).find("cl_khr_fp64") !=
                                std::string::npos;
      e.devices.push_back(d);
      e.ids.push_back(id);
    }
  }
  if (e.devices.empty()) e.error = "OpenCL platforms found but no device";
  return e;
}

std::string probe_device_line(const OpenClDevice& d) {
  std::ostringstream line;
  line << "device\t" << d.index << '\t' << d.type << '\t' << d.compute_units << '\t'
       << (d.fp64 ? 1 : 0) << '\t' << (d.context_error.empty() ? "ok" : one_field(d.context_error))
       << '\t' << one_field(d.platform) << '\t' << one_field(d.name) << '\t'
       << one_field(d.version);
  return line.str();
}

bool parse_probe_output(const std::string& out, std::vector<OpenClDevice>* devices,
                        std::string* reported, std::string* why) {
  auto fail = [&](const std::string& reason) {
    if (why) *why = reason;
    return false;
  };
  devices->clear();
  std::istringstream in(out);
  bool ended = false;
  for (std::string line; std::getline(in, line);) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.empty()) continue;
    if (ended) return fail("output after its end line: '" + line + "'");
    const std::vector<std::string> f = split_tabs(line);
    unsigned long v = 0;
    if (f[0] == "device") {
      OpenClDevice d;
      unsigned long index = 0, units = 0;
      if (f.size() != 9 || !parse_unsigned(f[1], &index) || !parse_unsigned(f[3], &units) ||
          (f[4] != "0" && f[4] != "1") || (f[2] != "gpu" && f[2] != "cpu" && f[2] != "other"))
        return fail("unreadable device line '" + line + "'");
      if (index != devices->size())
        return fail("device line " + std::to_string(index) + " out of order");
      d.index = static_cast<int>(index);
      d.type = f[2];
      d.compute_units = static_cast<unsigned>(units);
      d.fp64 = f[4] == "1";
      d.context_error = f[5] == "ok" ? "" : f[5];
      d.platform = f[6];
      d.name = f[7];
      d.version = f[8];
      devices->push_back(d);
    } else if (f[0] == "error" && f.size() >= 2) {
      if (reported) *reported = line.substr(6);
    } else if (f[0] == "end" && f.size() == 2 && parse_unsigned(f[1], &v)) {
      if (v != devices->size())
        return fail("end line counts " + f[1] + " devices, " + std::to_string(devices->size()) +
                    " listed");
      ended = true;
    } else {
      return fail("unreadable line '" + line + "'");
    }
  }
  if (!ended) return fail("no end line (output cut short)");
  return true;
}

}  // namespace sss
