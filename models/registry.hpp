// Maps a model's name to a type-erased model (a ModelPtr: the dynamics with their
// RK4 integrator, see engine/compiled_model.hpp), so that the CLI and the sweeps
// pick models by name. Built-in models register themselves in builtin(); a model
// compiled outside the engine will come in through add() from a plugin's
// registration function (see docs/architecture.md).
#pragma once

#include <functional>
#include <map>
#include <string>
#include <vector>

#include "engine/compiled_model.hpp"

namespace attain {

// An inline model's C++ that the compiler refused (its first errors in what()).
class ModelDoesNotCompile : public InputError {
 public:
  using InputError::InputError;
};

// How models that have no registered name are made: a model library a spec names by
// its path, and an inline model's generated C++. Reading a spec never builds a model
// itself; a program that can (the CLI: io/models, the compiler and the model cache)
// gives its registry a loader. Without one both are refused, saying so.
struct ModelLoader {
  std::function<ModelPtr(const std::string& library_path)> library;
  // ModelDoesNotCompile when the compiler refuses the source.
  std::function<ModelPtr(const std::string& source, const std::string& model_name)> inline_source;
};

class ModelRegistry {
 public:
  using Factory = std::function<ModelPtr()>;

  // Registers a factory under `name`; throws InternalError on a duplicate (a
  // plugin's mistake, not the user's input).
  // `origin` says where the model comes from ("built-in", a library's path).
  void add(const std::string& name, Factory factory, std::string origin = "built-in");

  // The model registered as `name`; throws InputError naming the model and listing
  // the known ones.
  [[nodiscard]] ModelPtr create(const std::string& name) const;

  [[nodiscard]] bool contains(const std::string& name) const;
  [[nodiscard]] std::string origin(const std::string& name) const;
  [[nodiscard]] std::vector<std::string> names() const;

  // The registry holding every model shipped in models/.
  static const ModelRegistry& builtin();

  void set_loader(ModelLoader loader) { loader_ = std::move(loader); }
  // Through the loader; InputError when this registry has none.
  [[nodiscard]] ModelPtr load_library(const std::string& library_path) const;
  [[nodiscard]] ModelPtr build_inline(const std::string& source, const std::string& model_name) const;

 private:
  ModelLoader loader_;
  struct Entry {
    Factory factory;
    std::string origin;
  };
  std::map<std::string, Entry> factories_;
};

}  // namespace attain
