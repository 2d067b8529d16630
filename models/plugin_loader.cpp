#include "models/plugin_loader.hpp"

#include <dlfcn.h>
#include <elf.h>
#include <sys/stat.h>

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <mutex>
#include <sstream>

#include "engine/errors.hpp"
#include "models/plugin.hpp"

namespace attain {

namespace {

// Whether `path` is a whole ELF shared object of this machine's kind, or why not. dlopen
// maps a library's segments and touches them: a segment that the file ends inside makes
// that a SIGBUS, not an error (a truncated library, a copy cut short). So the headers are
// checked against the file's size first: every program header's segment and every
// section's bytes lie inside the file.
std::string elf_defect(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  in.seekg(0, std::ios::end);
  const auto size = static_cast<std::uint64_t>(std::max<std::streamoff>(in.tellg(), 0));
  in.seekg(0);
  Elf64_Ehdr eh{};
  if (!in.read(reinterpret_cast<char*>(&eh), sizeof eh) || std::memcmp(eh.e_ident, ELFMAG, SELFMAG) != 0)
    return "is not a shared library";
  if (eh.e_ident[EI_CLASS] != ELFCLASS64 || eh.e_ident[EI_DATA] != ELFDATA2LSB || eh.e_type != ET_DYN)
    return "is not a 64-bit little-endian shared library";
  const auto table_fits = [size](std::uint64_t offset, std::uint64_t count, std::uint64_t entry) {
    return offset <= size && count <= (size - offset) / std::max<std::uint64_t>(entry, 1);
  };
  if (eh.e_phentsize != sizeof(Elf64_Phdr) || !table_fits(eh.e_phoff, eh.e_phnum, sizeof(Elf64_Phdr)))
    return "is cut short or damaged: its program headers lie outside its " + std::to_string(size) + " bytes";
  if (eh.e_shoff != 0 &&
      (eh.e_shentsize != sizeof(Elf64_Shdr) || !table_fits(eh.e_shoff, eh.e_shnum, sizeof(Elf64_Shdr))))
    return "is cut short or damaged: its section headers lie outside its " + std::to_string(size) + " bytes";
  in.seekg(static_cast<std::streamoff>(eh.e_phoff));
  for (unsigned k = 0; k < eh.e_phnum; ++k) {
    Elf64_Phdr ph{};
    if (!in.read(reinterpret_cast<char*>(&ph), sizeof ph)) return "is cut short";
    if (ph.p_offset > size || ph.p_filesz > size - ph.p_offset)
      return "is cut short or damaged: segment " + std::to_string(k) + " ends at byte " +
             std::to_string(ph.p_offset + ph.p_filesz) + " of a file of " + std::to_string(size);
  }
  if (eh.e_shoff != 0) {
    in.seekg(static_cast<std::streamoff>(eh.e_shoff));
    for (unsigned k = 0; k < eh.e_shnum; ++k) {
      Elf64_Shdr sh{};
      if (!in.read(reinterpret_cast<char*>(&sh), sizeof sh)) return "is cut short";
      if (sh.sh_type != SHT_NOBITS && (sh.sh_offset > size || sh.sh_size > size - sh.sh_offset))
        return "is cut short or damaged: section " + std::to_string(k) + " ends at byte " +
               std::to_string(sh.sh_offset + sh.sh_size) + " of a file of " + std::to_string(size);
    }
  }
  return "";
}

// A model library calls into the engine, which must then be in the global scope. The
// attain program is (it exports its symbols); a shared module that holds the engine (the
// Python module, loaded RTLD_LOCAL as Python loads every extension) is promoted to it here,
// when its first model library is loaded, rather than made global when it is imported.
void make_engine_visible_to_model_libraries() {
  static const bool promoted = [] {
    Dl_info info{};
    if (dladdr(reinterpret_cast<void*>(&make_engine_visible_to_model_libraries), &info) == 0 ||
        info.dli_fname == nullptr || *info.dli_fname == '\0')
      return false;
    // The main program is not found by name (nothing to do: it is global); a module is.
    return dlopen(info.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_GLOBAL) != nullptr;
  }();
  (void)promoted;
}

// dlopen of a path that is loaded already returns the library as it was then, and
// libraries stay loaded: in a process that runs several commands (the Python module), one
// rebuilt under the same path since would run its old code. What each path was when it was
// loaded, to refuse that.
std::string file_identity(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) return "";
  return std::to_string(st.st_dev) + ":" + std::to_string(st.st_ino) + ":" + std::to_string(st.st_size) + ":" +
         std::to_string(st.st_mtim.tv_sec) + "." + std::to_string(st.st_mtim.tv_nsec);
}
std::mutex g_loaded_mutex;
std::map<std::string, std::string> g_loaded;  // absolute path -> its identity when loaded (and kept)

bool changed_since_loaded(const std::string& absolute_path, const std::string& identity) {
  std::lock_guard lock(g_loaded_mutex);
  const auto it = g_loaded.find(absolute_path);
  return it != g_loaded.end() && it->second != identity;
}

void remember_loaded(const std::string& absolute_path, const std::string& identity) {
  std::lock_guard lock(g_loaded_mutex);
  g_loaded.emplace(absolute_path, identity);
}

}  // namespace

ModelPtr load_model_library(const std::string& path, const PluginBuild& expected) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError("model library '" + path + "': no such file");
  if (const std::string defect = elf_defect(path); !defect.empty())
    throw InputError("model library '" + path + "' " + defect +
                     (defect.rfind("is cut short", 0) == 0 ? " (rebuild it with 'attain build-model')"
                                                           : " (build one with 'attain build-model')"));
  make_engine_visible_to_model_libraries();
  const std::string absolute = fs::absolute(path).string();
  const std::string identity = file_identity(absolute);
  if (changed_since_loaded(absolute, identity))
    throw InputError("model library '" + path +
                     "' was rebuilt or replaced since this process loaded it: its old code would run; start a new "
                     "process, or build it under another name");
  // RTLD_NOW: a missing symbol is reported here, not as a crash at its first call.
  void* handle = dlopen(absolute.c_str(), RTLD_NOW | RTLD_LOCAL);
  if (handle == nullptr) {
    const char* why = dlerror();
    throw InputError("model library '" + path + "' cannot be loaded: " + (why != nullptr ? why : "unknown reason"));
  }
  using InfoFn = const plugin::Info* (*)();
  using MakeFn = void (*)(ModelPtr*);
  auto info_fn = reinterpret_cast<InfoFn>(dlsym(handle, "attain_plugin_info"));
  auto make_fn = reinterpret_cast<MakeFn>(dlsym(handle, "attain_plugin_make_model"));
  auto refuse = [&](const std::string& why) {
    dlclose(handle);
    throw InputError("model library '" + path + "' " + why);
  };
  if (info_fn == nullptr || make_fn == nullptr)
    refuse(
        "is not an attain model (it lacks attain_plugin_info or attain_plugin_make_model: build it with "
        "ATTAIN_MODEL(...) and 'attain build-model')");
  const plugin::Info* info = info_fn();
  if (info == nullptr || info->engine_build == nullptr || info->compiler == nullptr ||
      info->interface_version != plugin::kInterfaceVersion)
    refuse("was built for plugin interface " + std::to_string(info != nullptr ? info->interface_version : -1) +
           ", this attain has " + std::to_string(plugin::kInterfaceVersion) + ": rebuild it with 'attain build-model'");
  if (expected.engine_build != info->engine_build)
    refuse("was built for attain " + std::string(info->engine_build) + ", this is attain " + expected.engine_build +
           ": rebuild it with 'attain build-model'");
  if (expected.compiler != info->compiler)
    refuse("was built with the compiler '" + std::string(info->compiler) + "', this attain with '" + expected.compiler +
           "': rebuild it with 'attain build-model'");
  ModelPtr model;
  std::string failure;
  try {
    make_fn(&model);
  } catch (const std::exception& e) {
    failure = e.what();  // copied: the exception's code is in the library, closed only after the handler
  } catch (...) {
    failure = "an exception that is not a std::exception";
  }
  if (!failure.empty()) refuse("failed to make its model: " + failure);
  if (!model) refuse("made no model");
  remember_loaded(absolute, identity);
  return model;  // the handle stays open: the model's code is in it
}

void add_model_libraries(ModelRegistry& registry, const std::vector<std::string>& paths, const PluginBuild& expected) {
  for (const std::string& path : paths) {
    const ModelPtr model = load_model_library(path, expected);
    if (registry.contains(model->name()))
      throw InputError("model library '" + path + "' defines the model '" + model->name() +
                       "', but that name is taken (a built-in model or an earlier library): rename it");
    registry.add(
        model->name(), [model] { return model; }, path);
  }
}

std::vector<std::string> model_libraries_on_path(const std::string& search_path) {
  namespace fs = std::filesystem;
  std::vector<std::string> out;
  std::stringstream ss(search_path);
  std::string entry;
  while (std::getline(ss, entry, ':')) {
    if (entry.empty()) continue;
    std::error_code ec;
    if (fs::is_directory(entry, ec)) {
      std::vector<std::string> found;
      for (const auto& f : fs::directory_iterator(entry, ec))
        if (f.path().extension() == ".so") found.push_back(f.path().string());
      std::sort(found.begin(), found.end());
      out.insert(out.end(), found.begin(), found.end());
    } else {
      out.push_back(entry);
    }
  }
  return out;
}

}  // namespace attain
