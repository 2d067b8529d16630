#include "models/plugin_loader.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/errors.hpp"
#include "models/plugin.hpp"

namespace attain {

namespace {

// The first bytes of an ELF file: anything else is refused before dlopen sees it.
bool looks_like_elf(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  char magic[4] = {};
  return in.read(magic, 4) && std::memcmp(magic,
                                          "\x7f"
                                          "ELF",
                                          4) == 0;
}

}  // namespace

ModelPtr load_model_library(const std::string& path, const PluginBuild& expected) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError("model library '" + path + "': no such file");
  if (!looks_like_elf(path))
    throw InputError("model library '" + path + "' is not a shared library (build one with 'attain build-model')");
  // RTLD_NOW: a missing symbol is reported here, not as a crash at its first call.
  void* handle = dlopen(fs::absolute(path).c_str(), RTLD_NOW | RTLD_LOCAL);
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
