#include "opencl_series.h"

#include <CL/cl.h>

#include <cerrno>
#include <cfloat>
#include <cmath>
#include <cstddef>
#include <cstdlib>
#include <algorithm>
#include <map>
#include <mutex>
#include <stdexcept>
#include <tuple>
#include <utility>

#include "legendre_sum.h"
#include "opencl_probe.h"
#include "series_job.h"

extern const char* const kSphereSeriesKernelSource;

namespace sss {

// The job block is shared with the kernel: 8 tightly packed 32-bit fields.
static_assert(sizeof(sss_series_job) == 32, "sss_series_job layout");
static_assert(offsetof(sss_series_job, gamma_offset) == 0, "sss_series_job layout");
static_assert(offsetof(sss_series_job, split) == 8, "sss_series_job layout");
static_assert(offsetof(sss_series_job, c0_index) == 24, "sss_series_job layout");

namespace {

class ClError : public std::runtime_error {
 public:
  ClError(const std::string& what, cl_int code)
      : std::runtime_error(what + " failed (OpenCL error " + std::to_string(code) + ")") {}
};

void check(cl_int code, const char* what) {
  if (code != CL_SUCCESS) throw ClError(what, code);
}

// The in-process enumeration, only once the probe succeeded; the probe's context failures
// carried over.
OpenClEnumeration enumerate() {
  const OpenClProbe& probe = opencl_probe();
  OpenClEnumeration e;
  if (!probe.ok) {
    e.error = probe.error;
    return e;
  }
  e = enumerate_opencl();
  if (e.devices.size() != probe.devices.size()) {
    e.error = "OpenCL lists " + std::to_string(e.devices.size()) + " devices in-process but " +
              std::to_string(probe.devices.size()) + " in the probe";
    e.devices.clear();
    e.ids.clear();
    return e;
  }
  for (std::size_t i = 0; i < e.devices.size(); ++i)
    e.devices[i].context_error = probe.devices[i].context_error;
  return e;
}

// Device `index` of `e`, or null with `why`: no device at all, no such index, or one on
// which the probe could not create a context.
cl_device_id usable_device(const OpenClEnumeration& e, int index, std::string* why) {
  auto fail = [&](const std::string& reason) -> cl_device_id {
    if (why) *why = reason;
    return nullptr;
  };
  if (e.devices.empty()) return fail(e.error);
  if (index < 0 || index >= static_cast<int>(e.devices.size()))
    return fail("no OpenCL device " + std::to_string(index) + " (there are " +
                std::to_string(e.devices.size()) + "; see `sss-explorer devices`)");
  if (!e.devices[index].context_error.empty())
    return fail("device " + std::to_string(index) + " (" + e.devices[index].name +
                "): " + e.devices[index].context_error + " in the OpenCL probe");
  return e.ids[index];
}

// One device's context, queue and compiled kernel, built once per process.
struct DeviceRuntime {
  OpenClDevice info;
  cl_device_id id = nullptr;
  cl_context context = nullptr;
  cl_command_queue queue = nullptr;
  cl_program program = nullptr;
  cl_kernel kernel = nullptr;
  std::string build_options;
  int accumulators = 8, float_lanes = kOpenClFloatLanes;
  std::mutex mutex;  // one sum at a time per device
  // Per-order tables α_k = (k+1)/k, β_k = (2k+1)/k, grown on demand.
  std::vector<double> alpha_d, beta_d;
  std::vector<float> alpha_f, beta_f;
  cl_mem alpha_d_buf = nullptr, beta_d_buf = nullptr, alpha_f_buf = nullptr,
         beta_f_buf = nullptr;

  ~DeviceRuntime() {
    for (cl_mem m : {alpha_d_buf, beta_d_buf, alpha_f_buf, beta_f_buf})
      if (m) clReleaseMemObject(m);
    if (kernel) clReleaseKernel(kernel);
    if (program) clReleaseProgram(program);
    if (queue) clReleaseCommandQueue(queue);
    if (context) clReleaseContext(context);
  }
};

// Keyed by (device index, accumulators, float lanes): one build per process, device and
// shape.
using RuntimeKey = std::tuple<int, int, int>;
std::map<RuntimeKey, std::unique_ptr<DeviceRuntime>>& runtimes() {
  static std::map<RuntimeKey, std::unique_ptr<DeviceRuntime>> map;
  return map;
}
// Builds that failed, so that they are not retried (and leaked) on every call.
std::map<RuntimeKey, std::string>& failed_builds() {
  static std::map<RuntimeKey, std::string> map;
  return map;
}

std::mutex& runtimes_mutex() {
  static std::mutex m;
  return m;
}

std::unique_ptr<DeviceRuntime> build_runtime(const OpenClDevice& info, cl_device_id id,
                                             int accumulators, int float_lanes,
                                             std::ostream* log) {
  auto rt = std::make_unique<DeviceRuntime>();
  rt->info = info;
  rt->id = id;
  rt->accumulators = accumulators;
  rt->float_lanes = float_lanes;
  cl_int err = CL_SUCCESS;
  rt->context = clCreateContext(nullptr, 1, &id, nullptr, nullptr, &err);
  check(err, "clCreateContext");
  rt->queue = clCreateCommandQueue(rt->context, id, 0, &err);
  check(err, "clCreateCommandQueue");
  rt->build_options = "-cl-std=CL1.2 -DSSS_ACCUMULATORS=" + std::to_string(accumulators) +
                      " -DSSS_FLOAT_LANES=" + std::to_string(float_lanes) +
                      " -DSSS_DOUBLE_LANES=" + std::to_string(kOpenClDoubleLanes);
  if (info.fp64) rt->build_options += " -DSSS_HAVE_FP64";
  const char* source = kSphereSeriesKernelSource;
  rt->program = clCreateProgramWithSource(rt->context, 1, &source, nullptr, &err);
  check(err, "clCreateProgramWithSource");
  if (log)
    *log << "opencl: building sphere_series.cl for device " << info.index << " (" << info.name
         << ") with options: " << rt->build_options << "\n";
  const cl_int built = clBuildProgram(rt->program, 1, &id, rt->build_options.c_str(), nullptr,
                                      nullptr);
  std::size_t size = 0;
  clGetProgramBuildInfo(rt->program, id, CL_PROGRAM_BUILD_LOG, 0, nullptr, &size);
  std::string build_log(size, '\0');
  clGetProgramBuildInfo(rt->program, id, CL_PROGRAM_BUILD_LOG, size, build_log.data(), nullptr);
  while (!build_log.empty() && (build_log.back() == '\0' || build_log.back() == '\n'))
    build_log.pop_back();
  if (log && !build_log.empty()) *log << "opencl: build log:\n" << build_log << "\n";
  if (built != CL_SUCCESS) throw ClError("building sphere_series.cl: " + build_log, built);
  rt->kernel = clCreateKernel(rt->program, "reinsch_sum", &err);
  check(err, "clCreateKernel");
  return rt;
}

// A read-only buffer over host memory. `data` must outlive the buffer's use: per-call
// buffers wrap vectors that live until the blocking read-back (no copy on PoCL).
cl_mem upload(cl_context context, const void* data, std::size_t bytes,
              cl_mem_flags how = CL_MEM_USE_HOST_PTR) {
  cl_int err = CL_SUCCESS;
  // A zero-sized buffer is invalid in OpenCL: keep one element.
  static const double zero = 0;
  cl_mem m = clCreateBuffer(context, CL_MEM_READ_ONLY | how, bytes ? bytes : sizeof zero,
                            bytes ? const_cast<void*>(data) : const_cast<double*>(&zero),
                            &err);
  check(err, "clCreateBuffer");
  return m;
}

struct Buffer {  // released at scope exit
  cl_mem m = nullptr;
  ~Buffer() {
    if (m) clReleaseMemObject(m);
  }
};

void ensure_tables(DeviceRuntime& rt, std::size_t terms) {
  if (rt.alpha_d.size() >= terms && rt.alpha_d_buf) return;
  const std::size_t size = std::max<std::size_t>(terms, 2 * rt.alpha_d.size());
  rt.alpha_d.assign(size, 0.0);
  rt.beta_d.assign(size, 0.0);
  rt.alpha_f.assign(size, 0.0f);
  rt.beta_f.assign(size, 0.0f);
  for (std::size_t k = 1; k < size; ++k) {
    const double kd = static_cast<double>(k);
    rt.alpha_d[k] = (kd + 1) / kd;
    rt.beta_d[k] = (2 * kd + 1) / kd;
    rt.alpha_f[k] = static_cast<float>(rt.alpha_d[k]);
    rt.beta_f[k] = static_cast<float>(rt.beta_d[k]);
  }
  // New buffers first: if one fails, the runtime keeps no handle to a released buffer.
  Buffer a_d{upload(rt.context, rt.alpha_d.data(), size * sizeof(double))};
  Buffer b_d{upload(rt.context, rt.beta_d.data(), size * sizeof(double))};
  Buffer a_f{upload(rt.context, rt.alpha_f.data(), size * sizeof(float))};
  Buffer b_f{upload(rt.context, rt.beta_f.data(), size * sizeof(float))};
  for (cl_mem m : {rt.alpha_d_buf, rt.beta_d_buf, rt.alpha_f_buf, rt.beta_f_buf})
    if (m) clReleaseMemObject(m);
  rt.alpha_d_buf = std::exchange(a_d.m, nullptr);
  rt.beta_d_buf = std::exchange(b_d.m, nullptr);
  rt.alpha_f_buf = std::exchange(a_f.m, nullptr);
  rt.beta_f_buf = std::exchange(b_f.m, nullptr);
}


// Smallest split K such that the float part (orders ≥ K) models at most `budget` in the
// rounding model of legendre_sum.h with float's unit roundoff.
std::size_t float_split(const std::vector<double>& c, double budget) {
  double weighted = 0;
  std::size_t k = c.size();
  while (k > 1) {
    const double next =
        weighted + (kRoundingsPerTerm + kRoundingsPerOrder * static_cast<double>(k - 1)) * std::fabs(c[k - 1]);
    if (FLT_EPSILON * next > budget) break;
    weighted = next;
    --k;
  }
  return k;
}

class OpenClSummer : public SeriesSummer {
 public:
  OpenClSummer(DeviceRuntime& rt, std::string precision, double float_fraction,
               std::size_t local_size, std::ostream* log)
      : log_(log),
        rt_(rt),
        precision_(std::move(precision)),
        float_fraction_(float_fraction),
        local_size_(local_size),
        group_(static_cast<std::size_t>(rt.accumulators) * rt.float_lanes) {}

  std::string describe() const override {
    if (!fell_back_.empty())
      return CpuSeriesSummer().describe() + " after OpenCL failed: " + fell_back_;
    std::string s = "opencl device " + std::to_string(rt_.info.index) + ": " + rt_.info.name +
                    " (" + rt_.info.platform + "), ";
    if (!rt_.info.fp64) return s + "float (no fp64: plain float throughout)";
    return s + (precision_ == "double" ? "double" : "float, low orders in double");
  }
  std::string backend() const override { return "opencl"; }
  std::string precision() const override { return precision_; }

  // A failure on the device (memory, launch, read-back) falls back to the CPU for this
  // call, with a message on the log; describe() then says so.
  SeriesSumResult sum(const SeriesSumRequest& request) override {
    std::lock_guard<std::mutex> lock(rt_.mutex);
    fell_back_.clear();
    try {
      return sum_on_device(request);
    } catch (const std::exception& e) {
      clFinish(rt_.queue);  // nothing may still read the host vectors now unwound
      fell_back_ = e.what();
      if (log_) *log_ << "opencl: " << e.what() << "; summing on the CPU instead\n";
      return CpuSeriesSummer().sum(request);
    }
  }

 private:
  SeriesSumResult sum_on_device(const SeriesSumRequest& request) {
    const bool fp64 = rt_.info.fp64;
    const std::size_t channels = request.channels.size();
    std::size_t max_terms = 1;
    for (const SeriesCoefficients* c : request.channels)
      max_terms = std::max(max_terms, c->c.size());
    ensure_tables(rt_, max_terms);

    // Jobs: (channel, side); u = [near padded | far padded]; gamma per job.
    const std::size_t near_padded = padded(request.u_near.size());
    const std::size_t far_padded = padded(request.u_far.size());
    std::vector<double> u(near_padded + far_padded, 0.0);
    std::copy(request.u_near.begin(), request.u_near.end(), u.begin());
    std::copy(request.u_far.begin(), request.u_far.end(), u.begin() + near_padded);
    std::vector<sss_series_job> jobs;
    std::vector<double> gamma_d, c0;
    std::vector<float> gamma_f;
    std::size_t all_terms = 0;
    for (const SeriesCoefficients* c : request.channels) all_terms += 2 * c->c.size();
    gamma_d.reserve(all_terms);
    gamma_f.reserve(all_terms);
    SeriesSumResult result;
    std::size_t out_size = 0;
    for (std::size_t ch = 0; ch < channels; ++ch) {
      const std::vector<double>& c = request.channels[ch]->c;
      const std::size_t terms = std::max<std::size_t>(c.size(), 1);
      const double budget = float_fraction_ * request.scale[ch];
      const std::size_t split =
          !fp64 ? 0 : precision_ == "double" ? terms : float_split(c, budget);
      result.rounding_bound.push_back(
          rounding_model(c, fp64 ? DBL_EPSILON : FLT_EPSILON, 0, split) +
          rounding_model(c, FLT_EPSILON, split, c.size()));
      c0.push_back(c.empty() ? 0.0 : c[0]);
      for (int side = 0; side < 2; ++side) {
        const std::size_t samples = side ? request.u_far.size() : request.u_near.size();
        if (samples == 0) continue;
        sss_series_job job{};
        job.gamma_offset = static_cast<sss_u32>(gamma_d.size());
        job.terms = static_cast<sss_u32>(c.size());
        job.split = static_cast<sss_u32>(split);
        job.u_offset = static_cast<sss_u32>(side ? near_padded : 0);
        job.samples = static_cast<sss_u32>(padded(samples));
        job.out_offset = static_cast<sss_u32>(out_size);
        job.c0_index = static_cast<sss_u32>(ch);
        out_size += job.samples;
        for (std::size_t k = 0; k < c.size(); ++k) {
          const double g = k == 0 ? 0.0 : ((side && (k & 1)) ? -c[k] : c[k]) / double(k);
          gamma_d.push_back(g);
          gamma_f.push_back(static_cast<float>(g));
        }
        jobs.push_back(job);
      }
    }
    result.near.assign(channels, std::vector<double>(request.u_near.size()));
    result.far.assign(channels, std::vector<double>(request.u_far.size()));
    if (jobs.empty()) return result;

    Buffer jobs_buf{upload(rt_.context, jobs.data(), jobs.size() * sizeof(sss_series_job))};
    Buffer gamma_f_buf{upload(rt_.context, gamma_f.data(), gamma_f.size() * sizeof(float))};
    Buffer gamma_d_buf, u_buf, c0_buf, out_buf;
    std::vector<float> u_f, c0_f;
    cl_int err = CL_SUCCESS;
    if (fp64) {
      gamma_d_buf.m = upload(rt_.context, gamma_d.data(), gamma_d.size() * sizeof(double));
      u_buf.m = upload(rt_.context, u.data(), u.size() * sizeof(double));
      c0_buf.m = upload(rt_.context, c0.data(), c0.size() * sizeof(double));
    } else {
      u_f.assign(u.begin(), u.end());
      c0_f.assign(c0.begin(), c0.end());
      u_buf.m = upload(rt_.context, u_f.data(), u_f.size() * sizeof(float));
      c0_buf.m = upload(rt_.context, c0_f.data(), c0_f.size() * sizeof(float));
    }
    const std::size_t out_bytes = out_size * (fp64 ? sizeof(double) : sizeof(float));
    out_buf.m = clCreateBuffer(rt_.context, CL_MEM_WRITE_ONLY, out_bytes, nullptr, &err);
    check(err, "clCreateBuffer(out)");

    cl_kernel k = rt_.kernel;
    cl_uint arg = 0;
    auto set = [&](const cl_mem& m) { check(clSetKernelArg(k, arg++, sizeof(cl_mem), &m), "clSetKernelArg"); };
    set(jobs_buf.m);
    set(rt_.alpha_f_buf);
    set(rt_.beta_f_buf);
    set(gamma_f_buf.m);
    if (fp64) {
      set(rt_.alpha_d_buf);
      set(rt_.beta_d_buf);
      set(gamma_d_buf.m);
    }
    set(u_buf.m);
    set(c0_buf.m);
    set(out_buf.m);

    const std::size_t groups = std::max(near_padded, far_padded) / group_;
    const std::size_t global[2] = {(groups + local_size_ - 1) / local_size_ * local_size_,
                                   jobs.size()};
    const std::size_t local[2] = {local_size_, 1};
    check(clEnqueueNDRangeKernel(rt_.queue, k, 2, nullptr, global, local, 0, nullptr, nullptr),
          "clEnqueueNDRangeKernel");
    std::vector<double> out(out_size);
    if (fp64) {
      check(clEnqueueReadBuffer(rt_.queue, out_buf.m, CL_TRUE, 0, out_bytes, out.data(), 0,
                                nullptr, nullptr),
            "clEnqueueReadBuffer");
    } else {
      std::vector<float> out_f(out_size);
      check(clEnqueueReadBuffer(rt_.queue, out_buf.m, CL_TRUE, 0, out_bytes, out_f.data(), 0,
                                nullptr, nullptr),
            "clEnqueueReadBuffer");
      out.assign(out_f.begin(), out_f.end());
    }
    std::size_t j = 0;
    for (std::size_t ch = 0; ch < channels; ++ch) {
      for (int side = 0; side < 2; ++side) {
        std::vector<double>& dst = side ? result.far[ch] : result.near[ch];
        if (dst.empty()) continue;
        std::copy(out.begin() + jobs[j].out_offset,
                  out.begin() + jobs[j].out_offset + dst.size(), dst.begin());
        ++j;
      }
    }
    return result;
  }

 private:
  std::size_t padded(std::size_t n) const { return (n + group_ - 1) / group_ * group_; }

  std::ostream* log_;
  std::string fell_back_;
  DeviceRuntime& rt_;
  std::string precision_;
  double float_fraction_;
  std::size_t local_size_, group_;
};

}  // namespace

std::vector<OpenClDevice> opencl_devices(std::string* error) {
  const OpenClProbe& probe = opencl_probe();
  if (error) *error = probe.error;
  return probe.devices;
}

int resolve_opencl_device(int requested, std::string* why) {
  if (requested >= 0) return requested;
  const char* env = std::getenv("SSS_OPENCL_DEVICE");
  if (!env || !*env) return 0;
  char* end = nullptr;
  errno = 0;
  const long v = std::strtol(env, &end, 10);
  if (*end != '\0' || v < 0 || v > 1000 || errno == ERANGE) {
    if (why) *why = std::string("SSS_OPENCL_DEVICE='") + env + "' is not a device index in [0, 1000]";
    return -1;
  }
  return static_cast<int>(v);
}

void* opencl_device_handle(int index, std::string* why) {
  return usable_device(enumerate(), index, why);
}

std::unique_ptr<SeriesSummer> make_opencl_summer(const OpenClOptions& options,
                                                 std::string* why) {
  auto fail = [&](const std::string& reason) -> std::unique_ptr<SeriesSummer> {
    if (why) *why = reason;
    return nullptr;
  };
  if (options.precision != "double" && options.precision != "float")
    return fail("precision '" + options.precision + "' is not double or float");
  std::string device_why;
  const int index = resolve_opencl_device(options.device, &device_why);
  if (index < 0) return fail(device_why);
  if (options.accumulators != 1 && options.accumulators != 2 && options.accumulators != 4 &&
      options.accumulators != 8)
    return fail("accumulators must be 1, 2, 4 or 8");
  if (options.local_size < 1 || options.local_size > 256) return fail("local size must be 1..256");
  try {
    std::lock_guard<std::mutex> lock(runtimes_mutex());
    auto& map = runtimes();
    // Double needs no float vectors: with float's width equal to double's, a work-item is
    // one pass of double vectors, half the samples, twice the work-items to balance.
    const bool pure_double = options.precision == "double";
    const int float_lanes = pure_double ? kOpenClDoubleLanes : kOpenClFloatLanes;
    const RuntimeKey key{index, options.accumulators, float_lanes};
    if (const auto failed = failed_builds().find(key); failed != failed_builds().end())
      return fail(failed->second);
    auto it = map.find(key);
    if (it == map.end()) {
      const OpenClEnumeration e = enumerate();
      std::string device_error;
      if (!usable_device(e, index, &device_error)) return fail(device_error);
      if (options.precision == "double" && !e.devices[index].fp64)
        return fail("device " + std::to_string(index) + " (" + e.devices[index].name +
                    ") has no fp64 (cl_khr_fp64) for double precision");
      try {
        it = map.emplace(key, build_runtime(e.devices[index], e.ids[index], options.accumulators,
                                            float_lanes, options.log))
                 .first;
      } catch (const std::exception& build_error) {
        failed_builds()[key] = build_error.what();
        throw;
      }
    }
    DeviceRuntime& rt = *it->second;
    if (options.precision == "double" && !rt.info.fp64)
      return fail("device " + std::to_string(index) + " (" + rt.info.name +
                  ") has no fp64 (cl_khr_fp64) for double precision");
    return std::make_unique<OpenClSummer>(rt, options.precision, options.float_error_fraction,
                                          options.local_size, options.log);
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}

}  // namespace sss
