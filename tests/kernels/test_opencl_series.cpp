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

TEST_CASE("lopsided, near-only and far-only sample sets", "[opencl]") {
  auto device = summer("double");
  const Medium m{1.0, 0.01, 1.3};
  const double radius = 30.0, end = M_PI * radius;
  std::vector<std::vector<double>> sets(3);
  for (int i = 0; i < 1000; ++i) sets[0].push_back(0.45 * end * i / 999);  // near only
  for (int i = 0; i < 5; ++i) sets[1].push_back(end * (0.6 + 0.08 * i));    // far only
  sets[2] = sets[0];                                                        // 1000 near, 3 far
  for (double f : {0.7, 0.9, 1.0}) sets[2].push_back(f * end);
  for (const auto& s : sets) {
    const Profile p = sphere_profiles({m}, radius, s, {}, device.get())[0];
    const Profile cpu = sphere_profile(m, radius, s);
    INFO(s.size() << " samples");
    // The kernel runs the CPU's steps in the CPU's order: PoCL gives the same bits.
    for (std::size_t i = 0; i < s.size(); ++i) CHECK(p.exact[i] == cpu.exact[i]);
  }
}

TEST_CASE("OpenCL float stays honest and within 1e-5 at R0/z0 up to 1e6", "[opencl]") {
  // Here most orders go to float: the split is what keeps the error small.
  auto device = summer("float");
  struct Case { Medium medium; double radius; };
  for (const Case& c : {Case{{100.0, 0.0, 1.0}, 1e4}, Case{{1.0, 1e-4, 1.3}, 1e4},
                        Case{{10.0, 0.01, 2.0}, 5e3}}) {
    std::vector<double> s = {0.0};
    const double z0 = 1 / (c.medium.sigma_s_per_mm + c.medium.sigma_a_per_mm);
    for (double f : {0.3, 1.0, 3.0, 10.0, 30.0, 1e3, 1e5}) s.push_back(std::min(f * z0, M_PI * c.radius));
    const Profile p = sphere_profiles({c.medium}, c.radius, s, {}, device.get())[0];
    const Profile cpu = sphere_profile(c.medium, c.radius, s);
    INFO(to_string(c.medium) << ", R0 = " << c.radius << " on " << p.summed_on);
    for (std::size_t i = 0; i < s.size(); ++i) {
      const double diff = std::abs(p.exact[i] - cpu.exact[i]);
      CHECK(diff <= p.exact_error[i] + cpu.exact_error[i]);
      if (cpu.exact[i] > kFloatSignificantFractionOfPeak * cpu.peak)
        CHECK(diff / cpu.exact[i] <= kFloatRelative);
    }
  }
}
