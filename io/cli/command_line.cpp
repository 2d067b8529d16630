#include "io/cli/commands.hpp"

namespace attain::cli {

namespace {
std::string& stored() {
  static std::string s;
  return s;
}
}  // namespace

void set_command_line(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) {
    const std::string a = argv[i];
    const bool quote = a.find_first_of(" \t\"'") != std::string::npos || a.empty();
    s += (i ? " " : "") + (quote ? "'" + a + "'" : a);
  }
  stored() = s;
}

const std::string& command_line() { return stored(); }

}  // namespace attain::cli
