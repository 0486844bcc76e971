// The OpenCL tests: reported as skipped (exit 77, CTest SKIP_RETURN_CODE) where the
// machine has no OpenCL device, unless SSS_REQUIRE_OPENCL is set (CI), where that fails.
#define CATCH_CONFIG_RUNNER
#include <catch2/catch.hpp>
#include <cstdio>
#include <cstdlib>

#include "opencl_series.h"

int main(int argc, char** argv) {
  std::string why;
  if (sss::opencl_devices(&why).empty()) {
    if (std::getenv("SSS_REQUIRE_OPENCL")) {
      std::fprintf(stderr, "OpenCL tests: required, but %s\n", why.c_str());
      return 1;
    }
    std::fprintf(stderr, "OpenCL tests skipped: %s\n", why.c_str());
    return 77;
  }
  return Catch::Session().run(argc, argv);
}
