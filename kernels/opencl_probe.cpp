#include "opencl_probe.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <thread>

extern char** environ;

#ifndef SSS_OPENCL_PROBE_BUILD_PATH
#define SSS_OPENCL_PROBE_BUILD_PATH "sss-opencl-probe"
#endif

namespace sss {
namespace {

using Clock = std::chrono::steady_clock;

// The stdout protocol is a few lines per device; more than this is not the probe.
constexpr std::size_t kMaxOut = 1 << 20;
// Enough of stderr for a driver's last message.
constexpr std::size_t kMaxErr = 8 << 10;

std::string errno_text(const char* what, int code) {
  return std::string(what) + ": " + std::strerror(code);
}

// The last non-empty line of the child's stderr, quoted, or nothing.
std::string stderr_tail(const std::string& err) {
  std::size_t end = err.find_last_not_of("\n\r \t");
  if (end == std::string::npos) return {};
  const std::size_t start = err.find_last_of('\n', end);
  std::string line = err.substr(start == std::string::npos ? 0 : start + 1,
                                end + 1 - (start == std::string::npos ? 0 : start + 1));
  if (line.size() > 200) line = line.substr(0, 200) + "...";
  return "; its stderr ended: '" + line + "'";
}

std::string seconds_text(double s) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", s);
  return text;
}

void close_fd(int& fd) {
  if (fd >= 0) close(fd);
  fd = -1;
}

}  // namespace

std::string signal_name(int signal) {
  switch (signal) {
    case SIGABRT: return "SIGABRT";
    case SIGSEGV: return "SIGSEGV";
    case SIGBUS: return "SIGBUS";
    case SIGILL: return "SIGILL";
    case SIGFPE: return "SIGFPE";
    case SIGKILL: return "SIGKILL";
    case SIGTERM: return "SIGTERM";
    case SIGINT: return "SIGINT";
    case SIGHUP: return "SIGHUP";
    case SIGQUIT: return "SIGQUIT";
    case SIGPIPE: return "SIGPIPE";
    case SIGTRAP: return "SIGTRAP";
    case SIGSYS: return "SIGSYS";
    case SIGXCPU: return "SIGXCPU";
    default: return "signal " + std::to_string(signal);
  }
}

std::string opencl_probe_path() {
  if (const char* env = std::getenv("SSS_OPENCL_PROBE"); env && *env) return env;
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  if (n > 0) {
    std::string dir(self, static_cast<std::size_t>(n));
    dir.erase(dir.find_last_of('/') + 1);
    const std::string beside = dir + "sss-opencl-probe";
    if (access(beside.c_str(), X_OK) == 0) return beside;
  }
  return SSS_OPENCL_PROBE_BUILD_PATH;
}

bool opencl_probe_timeout(double* seconds, std::string* why) {
  *seconds = kOpenClProbeDefaultTimeoutS;
  const char* env = std::getenv("SSS_OPENCL_PROBE_TIMEOUT_S");
  if (!env || !*env) return true;
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(env, &end);
  // At most 600 s: a probe is a start-up cost, never minutes of waiting.
  if (*end != '\0' || errno == ERANGE || !(v > 0) || v > 600) {
    if (why)
      *why = std::string("SSS_OPENCL_PROBE_TIMEOUT_S='") + env +
             "' is not a number of seconds in (0, 600]";
    return false;
  }
  *seconds = v;
  return true;
}

OpenClProbeRun run_opencl_probe(const std::string& path, double timeout_s) {
  OpenClProbeRun r;
  r.path = path;
  r.timeout_s = timeout_s;
  const auto start = Clock::now();
  int out[2] = {-1, -1}, err[2] = {-1, -1};
  // Close-on-exec: no other child spawned meanwhile inherits the pipes and holds them open.
  if (pipe2(out, O_CLOEXEC) != 0 || pipe2(err, O_CLOEXEC) != 0) {
    r.start_error = errno_text("pipe2", errno);
    for (int* fd : {&out[0], &out[1], &err[0], &err[1]}) close_fd(*fd);
    return r;
  }
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
  posix_spawn_file_actions_adddup2(&actions, out[1], STDOUT_FILENO);
  posix_spawn_file_actions_adddup2(&actions, err[1], STDERR_FILENO);
  // The child starts with default signal handling and nothing blocked, whatever ours.
  posix_spawnattr_t attr;
  posix_spawnattr_init(&attr);
  sigset_t none, defaults;
  sigemptyset(&none);
  sigemptyset(&defaults);
  for (int s : {SIGPIPE, SIGABRT, SIGSEGV, SIGTERM, SIGINT, SIGCHLD}) sigaddset(&defaults, s);
  posix_spawnattr_setsigmask(&attr, &none);
  posix_spawnattr_setsigdefault(&attr, &defaults);
  posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETSIGMASK | POSIX_SPAWN_SETSIGDEF);
  char* argv[] = {const_cast<char*>(path.c_str()), nullptr};
  pid_t pid = -1;
  const int spawned = posix_spawn(&pid, path.c_str(), &actions, &attr, argv, environ);
  posix_spawn_file_actions_destroy(&actions);
  posix_spawnattr_destroy(&attr);
  close_fd(out[1]);
  close_fd(err[1]);
  if (spawned != 0) {
    r.start_error = std::strerror(spawned);
    close_fd(out[0]);
    close_fd(err[0]);
    return r;
  }
  const auto deadline = start + std::chrono::duration_cast<Clock::duration>(
                                    std::chrono::duration<double>(timeout_s));
  auto left_ms = [&] {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - Clock::now());
    return static_cast<int>(std::max<long long>(0, left.count()));
  };
  char buffer[4096];
  while (out[0] >= 0 || err[0] >= 0) {
    pollfd fds[2] = {{out[0], POLLIN, 0}, {err[0], POLLIN, 0}};
    const int ms = left_ms();
    if (ms == 0) break;
    const int ready = poll(fds, 2, ms);
    if (ready < 0 && errno == EINTR) continue;
    if (ready <= 0) break;
    for (int i = 0; i < 2; ++i) {
      if (!(fds[i].revents & (POLLIN | POLLHUP | POLLERR))) continue;
      int& fd = i == 0 ? out[0] : err[0];
      const ssize_t n = read(fd, buffer, sizeof buffer);
      if (n < 0 && errno == EINTR) continue;
      if (n <= 0) {
        close_fd(fd);
        continue;
      }
      std::string& text = i == 0 ? r.out : r.err;
      text.append(buffer, static_cast<std::size_t>(n));
      if (i == 0 && text.size() > kMaxOut) text.resize(kMaxOut);
      if (i == 1 && text.size() > kMaxErr) text.erase(0, text.size() - kMaxErr);
    }
  }
  close_fd(out[0]);
  close_fd(err[0]);
  // Both pipes closed (or the time is up): the child exits now, or is killed at the deadline.
  int status = 0;
  pid_t waited = 0;
  while ((waited = waitpid(pid, &status, WNOHANG)) == 0 && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  if (waited == 0) {
    kill(pid, SIGKILL);
    while ((waited = waitpid(pid, &status, 0)) < 0 && errno == EINTR) {
    }
    r.timed_out = true;
  }
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (waited < 0) {
    r.wait_error = errno_text("waitpid", errno);
  } else if (!r.timed_out) {
    if (WIFEXITED(status)) r.exit_status = WEXITSTATUS(status);
    if (WIFSIGNALED(status)) r.signal = WTERMSIG(status);
  }
  return r;
}

OpenClProbe classify_opencl_probe(const OpenClProbeRun& run) {
  OpenClProbe p;
  p.seconds = run.seconds;
  const std::string probe = "the OpenCL probe " + run.path;
  if (!run.start_error.empty()) {
    p.error = "the OpenCL probe could not be started (" + run.path + "): " + run.start_error;
    return p;
  }
  if (run.timed_out) {
    p.error = probe + " timed out after " + seconds_text(run.timeout_s) +
              " s (a hanging driver?) and was killed" + stderr_tail(run.err);
    return p;
  }
  if (!run.wait_error.empty()) {
    p.error = probe + ": its exit could not be read (" + run.wait_error + ")";
    return p;
  }
  if (run.signal != 0) {
    p.error = probe + " died with signal " + std::to_string(run.signal) + " (" +
              signal_name(run.signal) + "; a crashing driver?)" + stderr_tail(run.err);
    return p;
  }
  std::vector<OpenClDevice> devices;
  std::string reported, unreadable;
  const bool parsed = parse_probe_output(run.out, &devices, &reported, &unreadable);
  if (run.exit_status == 1 && parsed && devices.empty() && !reported.empty()) {
    p.error = reported + " (reported by " + probe + ")";
    return p;
  }
  if (run.exit_status != 0) {
    p.error = probe + " exited with status " + std::to_string(run.exit_status) + stderr_tail(run.err);
    return p;
  }
  if (!parsed) {
    p.error = probe + " printed output it should not: " + unreadable;
    return p;
  }
  if (devices.empty()) {
    p.error = probe + " reported no device" + (reported.empty() ? "" : ": " + reported);
    return p;
  }
  p.ok = true;
  p.devices = std::move(devices);
  return p;
}

const OpenClProbe& opencl_probe() {
  // A function-local static: initialised once, other threads wait for it.
  static const OpenClProbe probe = [] {
    double timeout = 0;
    std::string why;
    if (!opencl_probe_timeout(&timeout, &why)) {
      OpenClProbe p;
      p.error = why;
      return p;
    }
    return classify_opencl_probe(run_opencl_probe(opencl_probe_path(), timeout));
  }();
  return probe;
}

OpenClAutoChoice choose_opencl_gpu(const OpenClProbe& probe) {
  OpenClAutoChoice c;
  if (!probe.ok) {
    c.why = probe.error;
    return c;
  }
  std::string skipped;
  for (const OpenClDevice& d : probe.devices) {
    if (d.type != "gpu") continue;
    if (!d.fp64) skipped += (skipped.empty() ? "" : "; ") + d.name + " has no fp64";
    else if (!d.context_error.empty()) skipped += (skipped.empty() ? "" : "; ") + d.name + ": " + d.context_error;
    else {
      c.device = d.index;
      c.name = d.name;
      return c;
    }
  }
  c.why = skipped.empty() ? "no OpenCL GPU (" + std::to_string(probe.devices.size()) +
                                " device" + (probe.devices.size() == 1 ? "" : "s") + ", none a GPU)"
                          : "no usable OpenCL GPU (" + skipped + ")";
  return c;
}

}  // namespace sss
