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
  const McRings rings = mc_rings(o);
  McTally tally;
  tally.resize(o.batches, rings.inner_mm.size());
  trace(mc_setup(o), o.first_photon, o.photons,
        [&](const sss_mc_photon& p, std::uint64_t id) { tally.add(p, id, rings); }, progress, cancel);
  return tally;
}

void OpenClMonteCarlo::trace(const sss_mc_setup& setup, std::uint64_t first_photon,
                             std::uint64_t photons,
                             const std::function<void(const sss_mc_photon&, std::uint64_t)>& each,
                             const McProgress& progress, const std::atomic<bool>* cancel) {
  if (cancel && cancel->load()) throw Cancelled();
  constexpr std::size_t kDoubles = SSS_MC_PHOTON_DOUBLES;
  std::uint64_t done = 0;
  bool cancelled = false;
  std::exception_ptr thrown;  // from `progress`
  std::string failure;
  OpenClWorker& worker = OpenClWorker::instance();
  PayloadWriter request;
  request.put(std::int32_t(impl_->index)).put(setup).put(first_photon).put(photons);
  // The worker launches, the photons come back launch by launch and are handed on in
  // photon order whatever the launch sizes: the same tally for the same photons.
  const bool exchanged = worker.exchange(
      WorkerMessage::mc_run, request.bytes(), nullptr,
      [&](WorkerMessage message, const std::string& payload) {
        if (message != WorkerMessage::mc_photons) return WorkerReply::malformed;
        PayloadReader in(payload);
        const std::uint64_t first = in.get<std::uint64_t>();
        const std::uint32_t count = in.get<std::uint32_t>();
        std::size_t size = 0;
        const char* data = in.rest(&size);
        if (!in.ok() || first != first_photon + done || count > photons - done ||
            size != kDoubles * count * sizeof(double))
          return WorkerReply::malformed;
        for (std::uint32_t i = 0; i < count; ++i) {
          double v[kDoubles];
          std::memcpy(v, data + i * sizeof v, sizeof v);
          const sss_mc_photon p{v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7], v[8]};
          each(p, first + i);
        }
        done += count;
        try {
          if (progress) progress(done, photons);
        } catch (...) {  // stopped, then rethrown: the worker stays usable
          thrown = std::current_exception();
        }
        if (done == photons) return WorkerReply::done;
        cancelled = thrown || (cancel && cancel->load());
        worker.send(cancelled ? WorkerMessage::mc_stop : WorkerMessage::mc_continue, {}, &failure);
        return cancelled ? WorkerReply::done : WorkerReply::more;
      },
      &failure);
  if (thrown) std::rethrow_exception(thrown);
  if (!exchanged) throw std::runtime_error(failure);
  if (cancelled) throw Cancelled();
}

}  // namespace sss
