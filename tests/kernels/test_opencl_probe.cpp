// The OpenCL probe's client: its line format, how it names a child's failure, and the
// child process itself run on small shell scripts standing in for a broken probe.
#include <catch2/catch.hpp>

#include <sys/stat.h>

#include <csignal>
#include <cstdlib>
#include <fstream>

#include "opencl_probe.h"

using namespace sss;

namespace {

OpenClProbeRun finished(int status, const std::string& out, const std::string& err = "") {
  OpenClProbeRun r;
  r.path = "/bin/probe";
  r.timeout_s = 5;
  r.exit_status = status;
  r.out = out;
  r.err = err;
  return r;
}

OpenClDevice device(int index, const std::string& type, bool fp64, const std::string& name) {
  OpenClDevice d;
  d.index = index;
  d.type = type;
  d.fp64 = fp64;
  d.name = name;
  d.platform = "Test platform";
  d.version = "OpenCL 1.2";
  d.compute_units = 4;
  return d;
}

// An executable script in the test output directory.
std::string script(const std::string& name, const std::string& body) {
  const std::string path = std::string(SSS_TEST_OUTPUT_DIR) + "/" + name;
  std::ofstream(path) << "#!/bin/sh\n" << body << "\n";
  chmod(path.c_str(), 0755);
  return path;
}

// Restores an environment variable when the test leaves.
struct ScopedEnv {
  std::string name, old;
  bool had;
  ScopedEnv(const char* n, const char* value) : name(n), had(std::getenv(n) != nullptr) {
    if (had) old = std::getenv(n);
    if (value) setenv(n, value, 1);
    else unsetenv(n);
  }
  ~ScopedEnv() {
    if (had) setenv(name.c_str(), old.c_str(), 1);
    else unsetenv(name.c_str());
  }
};

}  // namespace

TEST_CASE("probe lines: a device round-trips, tabs and line breaks in names become spaces",
          "[probe]") {
  OpenClDevice d = device(0, "gpu", true, "Big\tGPU\nrev 2");
  d.context_error = "clCreateContext failed (OpenCL error -6)";
  const std::string out = probe_device_line(d) + "\nend\t1\n";
  std::vector<OpenClDevice> got;
  std::string reported, why;
  REQUIRE(parse_probe_output(out, &got, &reported, &why));
  REQUIRE(got.size() == 1);
  CHECK(got[0].name == "Big GPU rev 2");
  CHECK(got[0].type == "gpu");
  CHECK(got[0].fp64);
  CHECK(got[0].compute_units == 4);
  CHECK(got[0].platform == "Test platform");
  CHECK(got[0].version == "OpenCL 1.2");
  CHECK(got[0].context_error == d.context_error);
  CHECK(reported.empty());
}

TEST_CASE("probe output that is cut short or malformed is refused, saying where", "[probe]") {
  const std::string line = probe_device_line(device(0, "cpu", true, "cpu"));
  std::vector<OpenClDevice> got;
  std::string reported, why;
  CHECK_FALSE(parse_probe_output(line + "\n", &got, &reported, &why));
  CHECK_THAT(why, Catch::Contains("no end line"));
  CHECK_FALSE(parse_probe_output(line + "\nend\t2\n", &got, &reported, &why));
  CHECK_THAT(why, Catch::Contains("end line counts 2 devices, 1 listed"));
  CHECK_FALSE(parse_probe_output(probe_device_line(device(1, "cpu", true, "x")) + "\nend\t1\n",
                                 &got, &reported, &why));
  CHECK_THAT(why, Catch::Contains("out of order"));
  CHECK_FALSE(parse_probe_output("device\t0\tgpu\tmany\t1\tok\tp\tn\tv\nend\t1\n", &got,
                                 &reported, &why));
  CHECK_THAT(why, Catch::Contains("unreadable device line"));
  CHECK_FALSE(parse_probe_output("hello\n", &got, &reported, &why));
  CHECK_THAT(why, Catch::Contains("unreadable line 'hello'"));
}

TEST_CASE("a probe's failure is named: signal, time-out, status, report, start", "[probe]") {
  OpenClProbeRun killed = finished(-1, "", "pocl: Not enough memory to run on this device\n\n");
  killed.signal = SIGABRT;
  OpenClProbe p = classify_opencl_probe(killed);
  CHECK_FALSE(p.ok);
  CHECK_THAT(p.error, Catch::Contains("/bin/probe died with signal 6 (SIGABRT") &&
                          Catch::Contains("its stderr ended: 'pocl: Not enough memory"));

  OpenClProbeRun slow = finished(-1, "");
  slow.timed_out = true;
  slow.timeout_s = 1.5;
  CHECK_THAT(classify_opencl_probe(slow).error, Catch::Contains("timed out after 1.5 s"));

  CHECK_THAT(classify_opencl_probe(finished(3, "", "bad\n")).error,
             Catch::Contains("exited with status 3; its stderr ended: 'bad'"));

  p = classify_opencl_probe(finished(1, "error\tno OpenCL platform (none here)\nend\t0\n"));
  CHECK_FALSE(p.ok);
  CHECK_THAT(p.error, Catch::StartsWith("no OpenCL platform (none here)") &&
                          Catch::Contains("reported by the OpenCL probe /bin/probe"));

  OpenClProbeRun missing = finished(-1, "");
  missing.start_error = "No such file or directory";
  CHECK(classify_opencl_probe(missing).error ==
        "the OpenCL probe could not be started (/bin/probe): No such file or directory");

  CHECK_THAT(classify_opencl_probe(finished(0, "nonsense\n")).error,
             Catch::Contains("printed output it should not: unreadable line 'nonsense'"));
  CHECK_THAT(classify_opencl_probe(finished(0, "end\t0\n")).error,
             Catch::Contains("reported no device"));

  p = classify_opencl_probe(
      finished(0, probe_device_line(device(0, "cpu", true, "a")) + "\n" +
                      probe_device_line(device(1, "gpu", false, "b")) + "\nend\t2\n"));
  CHECK(p.ok);
  CHECK(p.error.empty());
  REQUIRE(p.devices.size() == 2);
  CHECK(p.devices[1].name == "b");
  CHECK(signal_name(SIGSEGV) == "SIGSEGV");
  CHECK(signal_name(64) == "signal 64");
}

TEST_CASE("the probe runs as a child: signals, time limit, exit status, output", "[probe]") {
  OpenClProbe p = classify_opencl_probe(run_opencl_probe(script("probe-abort.sh",
      "echo 'driver: giving up' >&2\nkill -ABRT $$"), 5));
  CHECK_THAT(p.error, Catch::Contains("died with signal 6 (SIGABRT") &&
                          Catch::Contains("'driver: giving up'"));

  // Killed at the limit and reaped: 0.3 s, and at most 2 s in all on a loaded machine
  // (the kill and reap take milliseconds; sleep would hold on for 30).
  const OpenClProbeRun hung = run_opencl_probe(script("probe-hang.sh", "exec sleep 30"), 0.3);
  CHECK(hung.timed_out);
  CHECK(hung.seconds >= 0.3);
  CHECK(hung.seconds < 2.0);
  CHECK_THAT(classify_opencl_probe(hung).error, Catch::Contains("timed out after 0.3 s"));

  CHECK_THAT(classify_opencl_probe(run_opencl_probe(script("probe-exit.sh", "exit 3"), 5)).error,
             Catch::Contains("exited with status 3"));

  const std::string nowhere = std::string(SSS_TEST_OUTPUT_DIR) + "/no-such-probe";
  CHECK_THAT(classify_opencl_probe(run_opencl_probe(nowhere, 5)).error,
             Catch::Contains("could not be started (" + nowhere + "): No such file"));

  // stdout is read in full, also past a pipe's buffer (64 KiB), while stderr fills too.
  p = classify_opencl_probe(run_opencl_probe(script("probe-ok.sh",
      "i=0; while [ $i -lt 20000 ]; do echo noise >&2; i=$((i+1)); done\n"
      "printf 'device\\t0\\tgpu\\t8\\t1\\tok\\tP\\tN\\tV\\nend\\t1\\n'"), 30));
  REQUIRE(p.ok);
  REQUIRE(p.devices.size() == 1);
  CHECK(p.devices[0].type == "gpu");
}

TEST_CASE("the probe's time limit comes from SSS_OPENCL_PROBE_TIMEOUT_S", "[probe]") {
  double seconds = 0;
  std::string why;
  {
    ScopedEnv env("SSS_OPENCL_PROBE_TIMEOUT_S", nullptr);
    CHECK(opencl_probe_timeout(&seconds, &why));
    CHECK(seconds == kOpenClProbeDefaultTimeoutS);
  }
  {
    ScopedEnv env("SSS_OPENCL_PROBE_TIMEOUT_S", "2.5");
    CHECK(opencl_probe_timeout(&seconds, &why));
    CHECK(seconds == 2.5);
  }
  for (const char* bad : {"soon", "0", "-1", "601", "1s"}) {
    ScopedEnv env("SSS_OPENCL_PROBE_TIMEOUT_S", bad);
    CHECK_FALSE(opencl_probe_timeout(&seconds, &why));
    CHECK_THAT(why, Catch::Contains(std::string("SSS_OPENCL_PROBE_TIMEOUT_S='") + bad + "'"));
  }
  {
    ScopedEnv env("SSS_OPENCL_PROBE", "/opt/probe");
    CHECK(opencl_probe_path() == "/opt/probe");
  }
}

TEST_CASE("the automatic backend: the first GPU with fp64, else the CPU and why", "[probe]") {
  OpenClProbe p;
  p.error = "the OpenCL probe /x died with signal 6 (SIGABRT)";
  CHECK(choose_opencl_gpu(p).device == -1);
  CHECK(choose_opencl_gpu(p).why == p.error);

  p.ok = true;
  p.error.clear();
  p.devices = {device(0, "cpu", true, "pocl")};
  CHECK(choose_opencl_gpu(p).device == -1);
  CHECK(choose_opencl_gpu(p).why == "no OpenCL GPU (1 device, none a GPU)");

  p.devices.push_back(device(1, "gpu", false, "small"));
  CHECK_THAT(choose_opencl_gpu(p).why, Catch::Contains("small has no fp64"));

  OpenClDevice broken = device(2, "gpu", true, "broken");
  broken.context_error = "clCreateContext failed (OpenCL error -2)";
  p.devices.push_back(broken);
  CHECK_THAT(choose_opencl_gpu(p).why, Catch::Contains("broken: clCreateContext failed"));

  p.devices.push_back(device(3, "gpu", true, "big"));
  const OpenClAutoChoice c = choose_opencl_gpu(p);
  CHECK(c.device == 3);
  CHECK(c.name == "big");
}
