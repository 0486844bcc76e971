#include "opencl_mc.h"

#include <cstring>
#include <exception>
#include <stdexcept>

#include "opencl_series.h"
#include "opencl_worker.h"
#include "sphere_series.h"

namespace sss {

// The device as the probe found it; the kernel is built and run in the OpenCL worker.
struct OpenClMonteCarlo::Impl {
  int index = 0;
  std::string name;
};

OpenClMonteCarlo::~OpenClMonteCarlo() = default;

std::unique_ptr<OpenClMonteCarlo> OpenClMonteCarlo::create(int device, std::string* why) {
  const int index = resolve_opencl_device(device, why);
  if (index < 0) return nullptr;
  const OpenClDevice* found = opencl_usable_device(index, why);
  if (!found) return nullptr;
  if (!found->fp64) {
    if (why) *why = "device " + std::to_string(index) + " (" + found->name + ") has no fp64";
    return nullptr;
  }
  std::string build_error;
  if (!OpenClWorker::instance().request(WorkerMessage::mc_build,
                                        PayloadWriter().put(std::int32_t(index)).bytes(),
                                        nullptr, &build_error)) {
    if (why) *why = build_error;
    return nullptr;
  }
  std::unique_ptr<OpenClMonteCarlo> mc(new OpenClMonteCarlo);
  mc->impl_ = std::make_unique<Impl>();
  mc->impl_->index = index;
  mc->impl_->name = found->name;
  return mc;
}

std::string OpenClMonteCarlo::describe() const { return "opencl: " + impl_->name + " (double)"; }

McTally OpenClMonteCarlo::run(const McOptions& o, const McProgress& progress,
                              const std::atomic<bool>* cancel) {
  validate(o);
  if (cancel && cancel->load()) throw Cancelled();
  const sss_mc_setup setup = mc_setup(o);
  const McRings rings = mc_rings(o);
  constexpr std::size_t kDoubles = SSS_MC_PHOTON_DOUBLES;
  McTally tally;
  tally.resize(o.batches, rings.inner_mm.size());
  std::uint64_t done = 0;
  bool cancelled = false;
  std::exception_ptr thrown;  // from `progress`
  std::string failure;
  OpenClWorker& worker = OpenClWorker::instance();
  PayloadWriter request;
  request.put(std::int32_t(impl_->index)).put(setup).put(o.first_photon).put(o.photons);
  // The worker launches, the photons come back launch by launch and are tallied here in
  // photon order whatever the launch sizes: the same tally for the same photons.
  const bool exchanged = worker.exchange(
      WorkerMessage::mc_run, request.bytes(), nullptr,
      [&](WorkerMessage message, const std::string& payload) {
        if (message != WorkerMessage::mc_photons) return WorkerReply::malformed;
        PayloadReader in(payload);
        const std::uint64_t first = in.get<std::uint64_t>();
        const std::uint32_t count = in.get<std::uint32_t>();
        std::size_t size = 0;
        const char* photons = in.rest(&size);
        if (!in.ok() || first != o.first_photon + done || count > o.photons - done ||
            size != kDoubles * count * sizeof(double))
          return WorkerReply::malformed;
        for (std::uint32_t i = 0; i < count; ++i) {
          double v[kDoubles];
          std::memcpy(v, photons + i * sizeof v, sizeof v);
          const sss_mc_photon p{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]};
          tally.add(p, first + i, rings);
        }
        done += count;
        try {
          if (progress) progress(done, o.photons);
        } catch (...) {  // stopped, then rethrown: the worker stays usable
          thrown = std::current_exception();
        }
        if (done == o.photons) return WorkerReply::done;
        cancelled = thrown || (cancel && cancel->load());
        worker.send(cancelled ? WorkerMessage::mc_stop : WorkerMessage::mc_continue, {}, &failure);
        return cancelled ? WorkerReply::done : WorkerReply::more;
      },
      &failure);
  if (thrown) std::rethrow_exception(thrown);
  if (!exchanged) throw std::runtime_error(failure);
  if (cancelled) throw Cancelled();
  return tally;
}

}  // namespace sss
