// Runs a command in a child process for CLI tests: captures stdout, stderr and the exit code.
#ifndef FORAGER_TESTS_COMMON_PROCESS_H_
#define FORAGER_TESTS_COMMON_PROCESS_H_

#include <string>
#include <vector>

namespace forager::testing {

struct ProcessResult {
  int exit_code = -1;  // the exit status, or 128 + signal number when killed by a signal
  std::string out;
  std::string err;
};

// Runs `argv` (argv[0] is a path) with the given extra environment ("K=V"), waiting at most
// `timeout_s` seconds (then SIGKILL, exit_code 137).
ProcessResult RunProcess(const std::vector<std::string>& argv, double timeout_s = 120,
                         const std::vector<std::string>& env = {});

// The forager executable of this build.
std::string ForagerExe();

// A fresh empty temporary directory, removed with its contents when the test program exits,
// unless a test failed or FORAGER_KEEP_TEST_DIRS is set (then its path is printed).
std::string MakeTempDir(const std::string& tag);

// Writes a file, creating nothing else.
void WriteFile(const std::string& path, const std::string& text);
std::string ReadFile(const std::string& path);

}  // namespace forager::testing

#endif  // FORAGER_TESTS_COMMON_PROCESS_H_
