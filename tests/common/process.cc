#include "process.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

extern char** environ;

namespace forager::testing {
namespace {

// The directories MakeTempDir made, removed when the test program exits: a full ctest run
// would otherwise leave a few dozen in /tmp each time. They stay (and are listed on stderr)
// when a test failed or FORAGER_KEEP_TEST_DIRS is set, so that what a test wrote can be read.
// Only the process that made them removes them (a forked child that exits removes nothing).
class TempDirs {
 public:
  ~TempDirs() {
    if (dirs_.empty() || getpid() != owner_) return;
    const bool failed = ::testing::UnitTest::GetInstance()->Failed();
    const char* keep = std::getenv("FORAGER_KEEP_TEST_DIRS");
    if (failed || (keep != nullptr && *keep != '\0')) {
      for (const auto& d : dirs_) std::fprintf(stderr, "kept test directory %s\n", d.c_str());
      return;
    }
    for (const auto& d : dirs_) {
      std::error_code ec;
      std::filesystem::remove_all(d, ec);
      if (ec) std::fprintf(stderr, "cannot remove %s: %s\n", d.c_str(), ec.message().c_str());
    }
  }
  void Add(const std::string& dir) {
    if (dirs_.empty()) owner_ = getpid();
    dirs_.push_back(dir);
  }

 private:
  std::vector<std::string> dirs_;
  pid_t owner_ = 0;
};

TempDirs& Made() {
  static TempDirs dirs;
  return dirs;
}

}  // namespace

ProcessResult RunProcess(const std::vector<std::string>& argv, double timeout_s,
                         const std::vector<std::string>& env) {
  int out_pipe[2], err_pipe[2];
  if (pipe(out_pipe) != 0 || pipe(err_pipe) != 0) throw std::runtime_error("pipe failed");
  pid_t pid = fork();
  if (pid == 0) {
    dup2(out_pipe[1], 1);
    dup2(err_pipe[1], 2);
    close(out_pipe[0]);
    close(err_pipe[0]);
    int devnull = open("/dev/null", O_RDONLY);
    dup2(devnull, 0);
    for (const auto& kv : env) putenv(const_cast<char*>(kv.c_str()));
    std::vector<char*> args;
    for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
    args.push_back(nullptr);
    execv(args[0], args.data());
    _exit(127);
  }
  close(out_pipe[1]);
  close(err_pipe[1]);
  ProcessResult r;
  auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  pollfd fds[2] = {{out_pipe[0], POLLIN, 0}, {err_pipe[0], POLLIN, 0}};
  int open_fds = 2;
  bool killed = false;
  while (open_fds > 0) {
    int ms = static_cast<int>(std::chrono::duration_cast<std::chrono::milliseconds>(
                                  deadline - std::chrono::steady_clock::now())
                                  .count());
    if (ms <= 0) {
      kill(pid, SIGKILL);
      killed = true;
      break;
    }
    if (poll(fds, 2, ms) <= 0) continue;
    for (int i = 0; i < 2; ++i) {
      if (fds[i].fd >= 0 && (fds[i].revents & (POLLIN | POLLHUP))) {
        char buf[4096];
        ssize_t n = read(fds[i].fd, buf, sizeof(buf));
        if (n <= 0) {
          close(fds[i].fd);
          fds[i].fd = -1;
          --open_fds;
        } else {
          (i == 0 ? r.out : r.err).append(buf, static_cast<size_t>(n));
        }
      }
    }
  }
  for (auto& f : fds) {
    if (f.fd >= 0) close(f.fd);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  if (killed) {
    r.exit_code = 137;
  } else if (WIFEXITED(status)) {
    r.exit_code = WEXITSTATUS(status);
  } else if (WIFSIGNALED(status)) {
    r.exit_code = 128 + WTERMSIG(status);
  }
  return r;
}

std::string ForagerExe() { return std::string(FORAGER_BINARY_DIR) + "/bin/forager"; }

std::string MakeTempDir(const std::string& tag) {
  std::string tmpl = "/tmp/forager_" + tag + "_XXXXXX";
  std::vector<char> buf(tmpl.begin(), tmpl.end());
  buf.push_back('\0');
  if (mkdtemp(buf.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  Made().Add(buf.data());
  return buf.data();
}

void WriteFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot write " + path);
  out << text;
}

std::string ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace forager::testing
