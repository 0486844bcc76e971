// Monte Carlo photon transport on an OpenCL device: the kernel runs the shared walk
// (core/mc_transport.h), the host tallies with core's McTally, so the two backends agree
// photon by photon up to the device's rounding.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <string>

#include "monte_carlo.h"

namespace sss {

class OpenClMonteCarlo {
 public:
  // device < 0: $SSS_OPENCL_DEVICE, else 0. Null with `why` (no platform, no such device,
  // no fp64, a failed build).
  static std::unique_ptr<OpenClMonteCarlo> create(int device, std::string* why);
  ~OpenClMonteCarlo();
  std::string describe() const;
  McTally run(const McOptions& options, const McProgress& progress = {},
              const std::atomic<bool>* cancel = nullptr);
  // The walk of `setup` for photons [first, first + count) on the device, each handed to
  // `each` in photon order (the tally of any shape: the ellipsoid's, issue #23).
  void trace(const sss_mc_setup& setup, std::uint64_t first, std::uint64_t count,
             const std::function<void(const sss_mc_photon&, std::uint64_t)>& each,
             const McProgress& progress = {}, const std::atomic<bool>* cancel = nullptr);

 private:
  OpenClMonteCarlo() = default;
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace sss
