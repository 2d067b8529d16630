// What the tests that drive the attain binary share: a command run through the
// shell with its output, and a temporary path of this test process's own.
#pragma once

#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <string>

namespace attain::test {

struct CliRun {
  int status;          // the exit code (128 + N for a signal, as the shell says)
  std::string output;  // stdout, and stderr unless left out
};

// A shell command line, with its stderr unless with_stderr is false.
inline CliRun run_command(const std::string& command, bool with_stderr = true) {
  const std::string cmd = command + (with_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* pipe = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf{};
  while (std::fgets(buf.data(), buf.size(), pipe) != nullptr) out += buf.data();
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), out};
}

#ifdef ATTAIN_BINARY
// attain with these arguments (as the shell splits them).
inline CliRun run_attain(const std::string& args, bool with_stderr = true) {
  return run_command(std::string(ATTAIN_BINARY) + " " + args, with_stderr);
}
#endif

// A path in the temporary folder, unique to this process: prefix_PID_name.
inline std::string temp_path(const std::string& prefix, const std::string& name) {
  return (std::filesystem::temp_directory_path() / (prefix + "_" + std::to_string(::getpid()) + "_" + name)).string();
}

}  // namespace attain::test
