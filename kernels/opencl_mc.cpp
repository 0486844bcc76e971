#include "opencl_mc.h"

#include <CL/cl.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "opencl_series.h"
#include "sphere_series.h"

extern const char* const kMcTransportKernelSource;

namespace sss {
namespace {

static_assert(sizeof(sss_mc_photon) == SSS_MC_PHOTON_DOUBLES * sizeof(double),
              "the kernel writes sss_mc_photon's fields as SSS_MC_PHOTON_DOUBLES doubles");

void check(cl_int code, const char* what) {
  if (code != CL_SUCCESS)
    throw std::runtime_error(std::string(what) + " failed (OpenCL error " + std::to_string(code) + ")");
}

constexpr std::size_t kPhotonsPerLaunch = std::size_t{1} << 18;  // 12 MB of results

}  // namespace

struct OpenClMonteCarlo::Impl {
  std::string name;
  cl_device_id id = nullptr;
  cl_context context = nullptr;
  cl_command_queue queue = nullptr;
  cl_program program = nullptr;
  cl_kernel kernel = nullptr;
  ~Impl() {
    if (kernel) clReleaseKernel(kernel);
    if (program) clReleaseProgram(program);
    if (queue) clReleaseCommandQueue(queue);
    if (context) clReleaseContext(context);
  }
};

OpenClMonteCarlo::~OpenClMonteCarlo() = default;

std::unique_ptr<OpenClMonteCarlo> OpenClMonteCarlo::create(int device, std::string* why) {
  const int index = resolve_opencl_device(device, why);
  if (index < 0) return nullptr;
  void* handle = opencl_device_handle(index, why);
  if (!handle) return nullptr;
  const auto devices = opencl_devices();
  if (!devices[index].fp64) {
    if (why) *why = "device " + std::to_string(index) + " (" + devices[index].name + ") has no fp64";
    return nullptr;
  }
  std::unique_ptr<OpenClMonteCarlo> mc(new OpenClMonteCarlo);
  mc->impl_ = std::make_unique<Impl>();
  Impl& d = *mc->impl_;
  d.id = static_cast<cl_device_id>(handle);
  d.name = devices[index].name;
  try {
    cl_int err = CL_SUCCESS;
    d.context = clCreateContext(nullptr, 1, &d.id, nullptr, nullptr, &err);
    check(err, "clCreateContext");
    d.queue = clCreateCommandQueue(d.context, d.id, 0, &err);
    check(err, "clCreateCommandQueue");
    const char* source = kMcTransportKernelSource;
    d.program = clCreateProgramWithSource(d.context, 1, &source, nullptr, &err);
    check(err, "clCreateProgramWithSource");
    if (clBuildProgram(d.program, 1, &d.id, "-cl-std=CL1.2", nullptr, nullptr) != CL_SUCCESS) {
      std::size_t size = 0;
      clGetProgramBuildInfo(d.program, d.id, CL_PROGRAM_BUILD_LOG, 0, nullptr, &size);
      std::string log(size, '\0');
      clGetProgramBuildInfo(d.program, d.id, CL_PROGRAM_BUILD_LOG, size, log.data(), nullptr);
      throw std::runtime_error("building mc_transport.cl: " + log);
    }
    d.kernel = clCreateKernel(d.program, "mc_trace", &err);
    check(err, "clCreateKernel");
  } catch (const std::exception& e) {
    if (why) *why = e.what();
    return nullptr;
  }
  return mc;
}

std::string OpenClMonteCarlo::describe() const { return "opencl: " + impl_->name + " (double)"; }

McTally OpenClMonteCarlo::run(const McOptions& o, const McProgress& progress,
                              const std::atomic<bool>* cancel) {
  validate(o);
  Impl& d = *impl_;
  const sss_mc_setup setup = mc_setup(o);
  const McRings rings = mc_rings(o);
  constexpr std::size_t kDoubles = SSS_MC_PHOTON_DOUBLES;
  cl_int err = CL_SUCCESS;
  cl_mem setup_buf = clCreateBuffer(d.context, CL_MEM_READ_ONLY | CL_MEM_COPY_HOST_PTR,
                                    sizeof setup, const_cast<sss_mc_setup*>(&setup), &err);
  check(err, "clCreateBuffer");
  const std::size_t chunk = std::min<std::uint64_t>(o.photons, kPhotonsPerLaunch);
  cl_mem out_buf = clCreateBuffer(d.context, CL_MEM_WRITE_ONLY, kDoubles * chunk * sizeof(double), nullptr, &err);
  if (err != CL_SUCCESS) clReleaseMemObject(setup_buf);
  check(err, "clCreateBuffer");
  std::vector<double> out(kDoubles * chunk);
  McTally tally;
  tally.resize(o.batches, rings.inner_mm.size());
  try {
    for (std::uint64_t done = 0; done < o.photons;) {
      if (cancel && cancel->load()) throw Cancelled();
      const cl_uint count = cl_uint(std::min<std::uint64_t>(chunk, o.photons - done));
      const cl_ulong first = o.first_photon + done;
      check(clSetKernelArg(d.kernel, 0, sizeof setup_buf, &setup_buf), "clSetKernelArg");
      check(clSetKernelArg(d.kernel, 1, sizeof first, &first), "clSetKernelArg");
      check(clSetKernelArg(d.kernel, 2, sizeof count, &count), "clSetKernelArg");
      check(clSetKernelArg(d.kernel, 3, sizeof out_buf, &out_buf), "clSetKernelArg");
      const std::size_t global = count;
      check(clEnqueueNDRangeKernel(d.queue, d.kernel, 1, nullptr, &global, nullptr, 0, nullptr, nullptr),
            "clEnqueueNDRangeKernel");
      check(clEnqueueReadBuffer(d.queue, out_buf, CL_TRUE, 0, kDoubles * count * sizeof(double), out.data(), 0,
                                nullptr, nullptr),
            "clEnqueueReadBuffer");
      for (cl_uint i = 0; i < count; ++i) {
        const double* v = &out[kDoubles * i];
        const sss_mc_photon p{v[0], v[1], v[2], v[3], v[4], v[5]};
        tally.add(p, first + i, rings);
      }
      done += count;
      if (progress) progress(done, o.photons);
    }
  } catch (...) {
    clReleaseMemObject(setup_buf);
    clReleaseMemObject(out_buf);
    throw;
  }
  clReleaseMemObject(setup_buf);
  clReleaseMemObject(out_buf);
  return tally;
}

}  // namespace sss
