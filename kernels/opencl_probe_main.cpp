// sss-opencl-probe: enumerates the OpenCL devices and creates a context on each, in a
// process of its own, so that a driver that aborts or hangs takes only this down. Prints
// the lines of opencl_enumerate.h on stdout; exit 0 with a device, 1 without.
#include <CL/cl.h>

#include <cstdio>

#include "opencl_enumerate.h"

int main(int argc, char**) {
  if (argc > 1) {
    std::fprintf(stderr, "usage: sss-opencl-probe (no arguments)\n");
    return 2;
  }
  sss::OpenClEnumeration e = sss::enumerate_opencl();
  for (std::size_t i = 0; i < e.devices.size(); ++i) {
    cl_device_id id = e.ids[i];
    cl_int err = CL_SUCCESS;
    cl_context context = clCreateContext(nullptr, 1, &id, nullptr, nullptr, &err);
    if (err != CL_SUCCESS || !context)
      e.devices[i].context_error = "clCreateContext failed (OpenCL error " + std::to_string(err) + ")";
    if (context) clReleaseContext(context);
    std::printf("%s\n", sss::probe_device_line(e.devices[i]).c_str());
  }
  if (!e.error.empty()) std::printf("error\t%s\n", e.error.c_str());
  std::printf("end\t%zu\n", e.devices.size());
  return e.devices.empty() ? 1 : 0;
}
