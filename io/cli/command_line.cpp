#include "io/cli/commands.hpp"

#include <string>
#include <vector>

namespace attain::cli {

namespace {
std::string& stored() {
  static std::string s;
  return s;
}
std::vector<std::string>& arguments() {
  static std::vector<std::string> a;
  return a;
}
std::string joined(const std::vector<std::string>& args) {
  std::string s;
  for (const std::string& a : args) {
    const bool quote = a.find_first_of(" \t\"'$;&|<>()*?") != std::string::npos || a.empty();
    s += (s.empty() ? "" : " ") + (quote ? "'" + a + "'" : a);
  }
  return s;
}
}  // namespace

void set_command_line(int argc, char** argv) {
  arguments().assign(argv, argv + argc);
  stored() = joined(arguments());
}

const std::string& command_line() { return stored(); }

std::string resume_command_line(int ranks) {
  std::vector<std::string> args;
  if (ranks > 1) args = {"mpirun", "-np", std::to_string(ranks)};
  for (const std::string& a : arguments())
    if (a != "--overwrite" && a != "--resume") args.push_back(a);
  args.emplace_back("--resume");
  return joined(args);
}

}  // namespace attain::cli
