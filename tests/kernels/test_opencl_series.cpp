// The OpenCL path against the mpmath reference and against the CPU path, both precisions.
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <sstream>

#include "cli/commands.h"
#include "opencl_series.h"
#include "reference_table.h"
#include "series_summer.h"
#include "tolerances.h"

using namespace sss;
using namespace sss::test;

namespace {

std::unique_ptr<SeriesSummer> summer(const std::string& precision) {
  OpenClOptions o;
  o.precision = precision;
  std::string why;
  auto s = make_opencl_summer(o, &why);
  INFO(why);
  REQUIRE(s);
  return s;
}

}  // namespace

TEST_CASE("OpenCL double meets the CPU path's contract on every reference case",
          "[opencl][reference]") {
  auto device = summer("double");
  for (const ReferenceCase& c : load_reference(default_reference_path())) {
    const Profile p = sphere_profiles({c.medium}, c.radius_mm, c.distance_mm, {}, device.get())[0];
    const Profile cpu = sphere_profile(c.medium, c.radius_mm, c.distance_mm);
    const ReferenceScore s = score_profile(c, p);
    INFO(c.name << " on " << p.summed_on);
    CHECK(s.max_relative <= kReferenceRelative);
    CHECK(s.max_absolute_of_peak <= kReferenceAbsoluteOfPeak);
    CHECK(s.worst_error_over_estimate <= 1.0);
    for (std::size_t i = 0; i < p.exact.size(); ++i) {
      // Same steps in the same order as the CPU: they differ at most by rounding.
      CHECK(std::abs(p.exact[i] - cpu.exact[i]) <= cpu.exact_error[i]);
      CHECK(p.exact_error[i] == cpu.exact_error[i]);
    }
  }
}

TEST_CASE("OpenCL float is within 1e-5 where the profile exceeds 1e-4 of its peak",
          "[opencl][reference]") {
  auto device = summer("float");
  for (const ReferenceCase& c : load_reference(default_reference_path())) {
    const Profile p = sphere_profiles({c.medium}, c.radius_mm, c.distance_mm, {}, device.get())[0];
    const Profile cpu = sphere_profile(c.medium, c.radius_mm, c.distance_mm);
    const long double peak = c.peak();
    double worst = 0;
    for (std::size_t i = 0; i < p.exact.size(); ++i) {
      INFO(c.name << " at s = " << c.distance_mm[i] << " on " << p.summed_on);
      REQUIRE(std::isfinite(p.exact[i]));
      REQUIRE(std::isfinite(p.exact_error[i]));
      const long double truth = std::isnan(c.exact[i]) ? 0 : c.exact[i];
      const double error = static_cast<double>(std::fabs(p.exact[i] - truth));
      CHECK(error <= p.exact_error[i] + static_cast<double>(kUnresolvedReferenceBound));
      CHECK(std::abs(p.exact[i] - cpu.exact[i]) <= p.exact_error[i] + cpu.exact_error[i]);
      if (truth > kFloatSignificantFractionOfPeak * peak) {
        worst = std::max(worst, error / static_cast<double>(truth));
        CHECK(p.significant(i));
      }
    }
    INFO(c.name << ": worst relative error above 1e-4 of the peak " << worst);
    CHECK(worst <= kFloatRelative);
  }
}

TEST_CASE("several channels in one call equal one channel at a time", "[opencl]") {
  auto device = summer("double");
  const std::vector<Medium> rgb = {{0.74, 0.032, 1.3}, {0.88, 0.17, 1.3}, {1.01, 0.48, 1.3}};
  std::vector<double> s;
  for (int i = 0; i < 300; ++i) s.push_back(M_PI * 20 * i / 299);  // both sides, ragged
  const auto together = sphere_profiles(rgb, 20.0, s, {}, device.get());
  for (std::size_t ch = 0; ch < 3; ++ch) {
    const auto alone = sphere_profiles({rgb[ch]}, 20.0, s, {}, device.get())[0];
    for (std::size_t i = 0; i < s.size(); ++i) CHECK(together[ch].exact[i] == alone.exact[i]);
  }
}

TEST_CASE("a device that does not exist falls back to the CPU with a message", "[opencl]") {
  OpenClOptions o;
  o.device = 99;
  std::string why;
  CHECK(make_opencl_summer(o, &why) == nullptr);
  CHECK_THAT(why, Catch::Contains("no OpenCL device 99"));

  std::ostringstream out, err, cpu_out, cpu_err;
  const std::vector<std::string> args = {"profile", "--sigma-s", "1", "--sigma-a", "0.01",
                                         "--radius", "10", "--distances", "0,1,30"};
  std::vector<std::string> opencl_args = args;
  for (const char* a : {"--backend", "opencl", "--device", "99"}) opencl_args.push_back(a);
  REQUIRE(cli::run(opencl_args, out, err) == 0);
  REQUIRE(cli::run(args, cpu_out, cpu_err) == 0);
  CHECK_THAT(err.str(), Catch::Contains("no OpenCL device 99") &&
                            Catch::Contains("falling back to the CPU path"));
  // The numbers are the CPU's; only the command line in the metadata differs.
  auto rows = [](const std::string& text) {
    std::string body;
    std::istringstream in(text);
    for (std::string line; std::getline(in, line);)
      if (line.rfind("#", 0) != 0) body += line + "\n";
    return body;
  };
  CHECK(rows(out.str()) == rows(cpu_out.str()));
}

TEST_CASE("a malformed SSS_OPENCL_DEVICE is refused by name", "[opencl]") {
  setenv("SSS_OPENCL_DEVICE", "first", 1);
  std::string why;
  CHECK(make_opencl_summer({}, &why) == nullptr);
  CHECK_THAT(why, Catch::Contains("SSS_OPENCL_DEVICE='first'"));
  unsetenv("SSS_OPENCL_DEVICE");
}
