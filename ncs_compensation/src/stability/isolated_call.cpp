#include "ncs_compensation/stability/isolated_call.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <vector>

namespace ncs {
namespace {

std::string tail(const std::string& text, int lines) {
  size_t pos = text.size();
  for (int i = 0; i <= lines && pos > 0; ++i) {
    pos = text.rfind('\n', pos - 1);
    if (pos == std::string::npos) return text;
  }
  return text.substr(pos + 1);
}

std::string readFile(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool writeAll(int fd, const char* data, size_t size) {
  while (size > 0) {
    const ssize_t n = ::write(fd, data, size);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    data += n;
    size -= static_cast<size_t>(n);
  }
  return true;
}

[[noreturn]] void childMain(const std::string& dir, int fd,
                            const std::function<std::string(const std::string&)>& work) {
  // _exit, never exit: the parent's stdio buffers and atexit handlers are not the child's to run.
  if (::chdir(dir.c_str()) != 0) _exit(kChildSetupFailed);
  const int log = ::open("solver.log", O_WRONLY | O_CREAT | O_TRUNC, 0600);
  if (log < 0 || ::dup2(log, STDOUT_FILENO) < 0 || ::dup2(log, STDERR_FILENO) < 0)
    _exit(kChildSetupFailed);
  ::close(log);
  std::string payload;
  try {
    payload = work(dir);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "isolated work threw: %s\n", e.what());
    std::fflush(nullptr);
    _exit(kChildThrew);
  } catch (...) {
    std::fprintf(stderr, "isolated work threw a non-standard exception\n");
    std::fflush(nullptr);
    _exit(kChildThrew);
  }
  std::fflush(nullptr);
  const uint64_t size = payload.size();
  if (!writeAll(fd, reinterpret_cast<const char*>(&size), sizeof(size)) ||
      !writeAll(fd, payload.data(), payload.size())) {
    _exit(kChildSetupFailed);
  }
  _exit(0);
}

std::string makeTempDir() {
  const char* base = std::getenv("TMPDIR");
  std::string pattern = std::string(base && *base ? base : "/tmp") + "/ncs_solver_XXXXXX";
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (!::mkdtemp(buffer.data())) {
    throw SolverError("cannot create a temporary directory from " + pattern + ": " +
                      std::strerror(errno));
  }
  return buffer.data();
}

}  // namespace

IsolatedOutcome runIsolated(const std::string& what,
                            const std::function<std::string(const std::string& dir)>& work,
                            const IsolatedOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  const std::string dir = makeTempDir();
  auto cleanup = [&dir]() {
    std::error_code ignored;
    std::filesystem::remove_all(dir, ignored);
  };
  int fds[2];
  if (::pipe(fds) != 0) {
    cleanup();
    throw SolverError(what + ": cannot create a pipe: " + std::strerror(errno));
  }
  std::cout.flush();
  std::cerr.flush();
  std::fflush(nullptr);
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    cleanup();
    throw SolverError(what + ": fork failed: " + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    childMain(dir, fds[1], work);
  }
  ::close(fds[1]);

  std::string received;
  bool timed_out = false;
  char buffer[65536];
  while (true) {
    const double elapsed =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    const double left = options.timeout_s - elapsed;
    if (left <= 0.0) {
      timed_out = true;
      break;
    }
    pollfd pfd{fds[0], POLLIN, 0};
    const int ready = ::poll(&pfd, 1, static_cast<int>(std::min(left * 1000.0, 1e9)) + 1);
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) continue;  // re-check the clock
    const ssize_t n = ::read(fds[0], buffer, sizeof(buffer));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // EOF: the child is done (or dead)
    received.append(buffer, static_cast<size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  IsolatedOutcome outcome;
  outcome.log = readFile(dir + "/solver.log");
  cleanup();
  outcome.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  const std::string log_tail =
      outcome.log.empty() ? "" : "; its last output:\n" + tail(outcome.log, 12);
  if (timed_out) {
    throw SolverError(what + ": no result within the time limit of " +
                      std::to_string(options.timeout_s) + " s; the solver process was killed" +
                      log_tail);
  }
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    throw SolverError(what + ": the solver process was killed by signal " + std::to_string(sig) +
                      " (" + strsignal(sig) + ")" + log_tail);
  }
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  if (code != 0) {
    std::string meaning = code == kChildSetupFailed
                              ? "could not enter its temporary directory or open its log"
                          : code == kChildThrew  ? "the work threw an exception"
                          : options.explain_exit ? options.explain_exit(code)
                                                 : "";
    throw SolverError(what + ": the solver process exited with code " + std::to_string(code) +
                      (meaning.empty() ? "" : " (" + meaning + ")") + log_tail);
  }
  uint64_t size = 0;
  if (received.size() < sizeof(size)) {
    throw SolverError(what + ": the solver process ended without sending a result" + log_tail);
  }
  std::memcpy(&size, received.data(), sizeof(size));
  if (received.size() != sizeof(size) + size) {
    throw SolverError(what + ": the solver process sent " +
                      std::to_string(received.size() - sizeof(size)) + " bytes of a " +
                      std::to_string(size) + "-byte result" + log_tail);
  }
  outcome.payload = received.substr(sizeof(size));
  return outcome;
}

}  // namespace ncs
