#include "io/models/installation.hpp"

#include <dlfcn.h>
#include <link.h>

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
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  // The object that holds this function: the main program (its name in dladdr is argv[0]
  // or empty; /proc/self/exe is its real path), or a shared module, named as it was
  // opened (a relative name is taken against the present folder).
  link_map* self = nullptr;
  link_map* main_program = nullptr;
  if (void* handle = dlopen(nullptr, RTLD_NOW); handle != nullptr) {
    dlinfo(handle, RTLD_DI_LINKMAP, &main_program);
    dlclose(handle);
  }
  if (dladdr1(reinterpret_cast<void*>(&code_folder), &info, reinterpret_cast<void**>(&self), RTLD_DL_LINKMAP) != 0 &&
      self != nullptr && self != main_program && info.dli_fname != nullptr && *info.dli_fname != '\0') {
    std::error_code e1, e2;
    const fs::path real = fs::canonical(fs::absolute(info.dli_fname, e1), e2);
    if (!e1 && !e2) return real.parent_path();
  }
  if (ec) throw IoError("cannot tell where attain is (/proc/self/exe: " + ec.message() + ")");
  return exe.parent_path();
}

fs::path headers() {
  if (const char* dir = env("ATTAIN_INCLUDE_DIR")) return dir;
  const fs::path code = code_folder();
  return first_of(
      {code / "include" / "attain", code.parent_path() / "include" / "attain"},
      [](const fs::path& c, std::error_code& ec) { return fs::is_regular_file(c / "models" / "plugin.hpp", ec); },
      "attain's headers (models/plugin.hpp, for model libraries)", "ATTAIN_INCLUDE_DIR");
}

fs::path plot_script() {
  if (const char* script = env("ATTAIN_PLOT_SCRIPT")) return script;
  const fs::path code = code_folder();
  return first_of(
      {code / "share" / "attain" / "attain_plot.py", code.parent_path() / "share" / "attain" / "attain_plot.py"},
      [](const fs::path& c, std::error_code& ec) { return fs::is_regular_file(c, ec); },
      "attain's plot script (attain_plot.py)", "ATTAIN_PLOT_SCRIPT");
}

}  // namespace attain::installation
