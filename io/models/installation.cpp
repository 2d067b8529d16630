#include "io/models/installation.hpp"

#include <dlfcn.h>

#include <cstdlib>
#include <vector>

#include "engine/errors.hpp"

namespace attain::installation {

namespace fs = std::filesystem;

namespace {

const char* env(const char* name) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : nullptr;
}

// The first of the candidates (relative to the code's folder) for which `holds` is true.
template <class Holds>
fs::path first_of(const std::vector<fs::path>& candidates, Holds holds, const std::string& what,
                  const std::string& variable) {
  std::string looked;
  for (const fs::path& c : candidates) {
    std::error_code ec;
    if (holds(c, ec)) return c;
    looked += (looked.empty() ? "" : ", ") + c.string();
  }
  throw InputError(what + " not found (looked in " + looked + "): a broken installation? " + variable +
                   " names another");
}

}  // namespace

fs::path code_folder() {
  Dl_info info{};
  // The address of this function is in the file that holds this code.
  if (dladdr(reinterpret_cast<void*>(&code_folder), &info) != 0 && info.dli_fname != nullptr &&
      *info.dli_fname != '\0') {
    std::error_code ec;
    // dladdr names the main program by argv[0] as run; /proc/self/exe is its real path.
    fs::path file = info.dli_fname;
    if (file.is_relative() || file.filename() == file) file = fs::read_symlink("/proc/self/exe", ec);
    const fs::path real = fs::canonical(file, ec);
    if (!ec) return real.parent_path();
  }
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw IoError("cannot tell where attain is (/proc/self/exe: " + ec.message() + ")");
  return exe.parent_path();
}

fs::path headers() {
  if (const char* dir = env("ATTAIN_INCLUDE_DIR")) return dir;
  const fs::path code = code_folder();
  return first_of(
      {code.parent_path() / "include" / "attain", code / "include" / "attain"},
      [](const fs::path& c, std::error_code& ec) { return fs::is_regular_file(c / "models" / "plugin.hpp", ec); },
      "attain's headers (models/plugin.hpp, for model libraries)", "ATTAIN_INCLUDE_DIR");
}

fs::path plot_script() {
  if (const char* script = env("ATTAIN_PLOT_SCRIPT")) return script;
  const fs::path code = code_folder();
  return first_of(
      {code.parent_path() / "share" / "attain" / "attain_plot.py", code / "share" / "attain" / "attain_plot.py"},
      [](const fs::path& c, std::error_code& ec) { return fs::is_regular_file(c, ec); },
      "attain's plot script (attain_plot.py)", "ATTAIN_PLOT_SCRIPT");
}

}  // namespace attain::installation
