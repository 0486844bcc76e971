
#include <fcntl.h>
#include <spawn.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <stdexcept>
#include <vector>

extern char** environ;

// Whole-process timings: sss-explorer as a script calls it (start-up, compute, CSV, exit)
// beside the scipy peer (bench/scipy_peer.py) in a warm interpreter: `--help`, and
// `profile` at 1024, 16384 and 65536 samples over the whole sphere for Skin1 red at three
// radii, with the targets.
namespace sss::bench {
namespace {

struct ProcessRun {
  double wall_ms = 0;
  double max_rss_mb = 0;
  std::size_t stdout_bytes = 0;
};

// Runs `argv` with stdout into a pipe that is read to the end (as a script's caller would)
// and stderr to /dev/null; throws unless it exits with status 0.
ProcessRun run_process(const std::vector<std::string>& argv) {
  int pipe_fds[2];
  if (pipe(pipe_fds) != 0) throw std::runtime_error("pipe failed");
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_adddup2(&actions, pipe_fds[1], STDOUT_FILENO);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[0]);
  posix_spawn_file_actions_addclose(&actions, pipe_fds[1]);
  posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, "/dev/null", O_WRONLY, 0);
  std::vector<char*> args;
  for (const std::string& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  const auto start = std::chrono::steady_clock::now();
  pid_t pid = 0;
  const int spawned = posix_spawn(&pid, args[0], &actions, nullptr, args.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  close(pipe_fds[1]);
  if (spawned != 0) {
    close(pipe_fds[0]);
    throw std::runtime_error("cannot start " + argv[0]);
  }
  ProcessRun r;
  char buffer[1 << 16];
  for (ssize_t n; (n = read(pipe_fds[0], buffer, sizeof buffer)) != 0;)
    if (n > 0) r.stdout_bytes += static_cast<std::size_t>(n);
    else if (errno != EINTR) break;
  close(pipe_fds[0]);
  int status = 0;
  rusage usage{};
  wait4(pid, &status, 0, &usage);
  r.wall_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  r.max_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw std::runtime_error(argv[0] + " " + argv[1] + " failed");
  return r;
}

// Median wall time and RSS of `runs` runs, after one unmeasured run (page cache warm);
// with `between`, half the runs before it and half after, so that the median brackets
// whatever `between` measures on a machine whose speed drifts.
ProcessRun median_process(const std::vector<std::string>& argv, int runs,
                          const std::function<void()>& between = {}) {
  run_process(argv);
  std::vector<ProcessRun> all;
  for (int i = 0; i < runs; ++i) {
    if (between && i == runs / 2) between();
    all.push_back(run_process(argv));
  }
  std::sort(all.begin(), all.end(),
            [](const ProcessRun& a, const ProcessRun& b) { return a.wall_ms < b.wall_ms; });
  return all[all.size() / 2];
}

std::string number_text(double v) {
  char b[40];
  std::snprintf(b, sizeof b, "%.17g", v);
  return b;
}

struct PeerTiming {
  double compute_ms = 0, csv_ms = 0, total_ms = 0;
};

double json_number(const std::string& json, const std::string& key) {
  const auto at = json.find("\"" + key + "\":");
  if (at == std::string::npos) throw std::runtime_error("peer output lacks " + key + ": " + json);
  return std::strtod(json.c_str() + at + key.size() + 3, nullptr);
}

PeerTiming run_peer(const std::string& python, const std::string& script, double radius,
                    int samples, const std::string& max_distance, int runs) {
  const std::string command = python + " " + script + " --radius " + number_text(radius) +
                              " --samples " + std::to_string(samples) + " --max-distance " +
                              max_distance + " --runs " + std::to_string(runs);
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) throw std::runtime_error("cannot run " + command);
  std::string json;
  char buffer[4096];
  while (std::fgets(buffer, sizeof buffer, pipe)) json += buffer;
  if (pclose(pipe) != 0) throw std::runtime_error("the peer failed: " + command);
  return {json_number(json, "compute_ms"), json_number(json, "csv_ms"), json_number(json, "total_ms")};
}

// This process's own peak RSS (VmHWM), MB: a child's peak RSS counts it too, since
// posix_spawn's child shares this memory until it execs.
double own_peak_rss_mb() {
  FILE* f = std::fopen("/proc/self/status", "r");
  if (!f) return 0;
  char line[256];
  double kb = 0;
  while (std::fgets(line, sizeof line, f))
    if (std::sscanf(line, "VmHWM: %lf kB", &kb) == 1) break;
  std::fclose(f);
  return kb / 1024.0;
}

std::string process_table(const std::string& explorer, const std::string& python,
                          const std::string& peer_script, int runs) {
  std::string md;
  char line[768];
  const ProcessRun help = median_process({explorer, "--help"}, runs);
  const ProcessRun start = median_process({python, "-c", "import numpy, scipy.special"},
                                          std::max(3, runs / 3));
  std::snprintf(line, sizeof line,
                "Whole processes, started with posix_spawn by `sss-process-bench`, stdout read "
                "to the end through a pipe; medians, half of each profile's runs before its peer's "
                "and half after. Peak RSS is the child's (wait4), which "
                "counts the launcher's %.1f MB it starts from. `sss-explorer --help`: %.1f ms, "
                "%.1f MB peak RSS (%d runs). For scale, the interpreter the peer needs, "
                "`python3 -c 'import numpy, scipy.special'`: %.0f ms, %.0f MB.\n\n",
                own_peak_rss_mb(), help.wall_ms, help.max_rss_mb, runs, start.wall_ms,
                start.max_rss_mb);
  md += line;
  md += "`sss-explorer profile --sigma-s 0.74 --sigma-a 0.032 --radius R0 --samples N "
        "--max-distance πR0` (Skin1 red, the whole sphere) against the scipy peer's compute "
        "and CSV (`np.savetxt`), in a warm interpreter, same parameters: compute and CSV "
        "each timed alone, total the two in one run, each a median of its own. Targets "
        "(issue 14): not slower than the peer at 1024 samples, 5× faster at 16,384.\n\n";
  md += "| samples | R0 (mm) | sss-explorer process (ms) | peak RSS (MB) | CSV (MB) | peer compute "
        "(ms) | peer CSV (ms) | peer total (ms) | peer / process | target |\n";
  md += "|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (int samples : {1024, 16384, 65536}) {
    const int process_runs = samples >= 65536 ? std::max(4, runs / 4) : samples > 1024 ? std::max(6, runs / 2) : runs;
    const int peer_runs = samples >= 65536 ? 3 : samples > 1024 ? 7 : 20;
    for (double radius : {1.5, 10.0, 100.0}) {
      const std::string max_distance = number_text(M_PI * radius);
      PeerTiming peer;
      const ProcessRun p = median_process(
          {explorer, "profile", "--sigma-s", "0.74", "--sigma-a", "0.032", "--eta", "1.3",
           "--radius", number_text(radius), "--samples", std::to_string(samples),
           "--max-distance", max_distance},
          process_runs,
          [&] { peer = run_peer(python, peer_script, radius, samples, max_distance, peer_runs); });
      const double ratio = peer.total_ms / p.wall_ms;
      const char* target = samples == 1024    ? (ratio >= 1 ? "≥ 1: met" : "≥ 1: **missed**")
                           : samples == 16384 ? (ratio >= 5 ? "≥ 5: met" : "≥ 5: **missed**")
                                              : "";
      std::snprintf(line, sizeof line,
                    "| %d | %g | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f× | %s |\n", samples,
                    radius, p.wall_ms, p.max_rss_mb, static_cast<double>(p.stdout_bytes) / 1e6,
                    peer.compute_ms, peer.csv_ms, peer.total_ms, ratio, target);
      md += line;
    }
  }
  return md;
}

}  // namespace
}  // namespace sss::bench

// sss-process-bench [--runs N]: the table on stdout (sss-bench puts it into the README). A
// process of its own, small, so that the children's peak RSS is theirs.
int main(int argc, char** argv) {
  int runs = 21;
  if (argc == 3 && !std::strcmp(argv[1], "--runs")) runs = std::max(3, std::atoi(argv[2]));
  else if (argc != 1) {
    std::fprintf(stderr, "usage: sss-process-bench [--runs N]\n");
    return 2;
  }
  try {
    std::fputs(sss::bench::process_table(SSS_EXPLORER_BINARY, SSS_PYTHON, SSS_SCIPY_PEER, runs)
                   .c_str(),
               stdout);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "sss-process-bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
