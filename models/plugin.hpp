// A model in one C++ file, loaded at run time: the same struct as models/*.hpp
// (compile-time sizes, info(), one templated rhs), then one line
//
//     ATTAIN_MODEL(DampedPendulum)
//
// and `attain build-model pendulum.cpp -o libpendulum.so` builds it against this
// attain's headers, with the compiler and flags attain itself was built with.
// A spec then names the library (`model = "libpendulum.so"`), or `--models PATH`
// / ATTAIN_MODEL_PATH loads it for every command.
//
// The library exports two C functions: attain_plugin_info() says which plugin
// interface, attain build and compiler it was made with, and is checked before
// anything else is called; attain_plugin_make_model() makes the model (its AD
// dynamics and the RK4 integrator compiled for it, as for a built-in model).
#pragma once

#include "engine/compiled_model.hpp"
#include "engine/model/model_info.hpp"

namespace attain::plugin {

// Bumped whenever what crosses the library boundary changes (ModelPtr, ModelInfo, Model,
// the RK4 integrator's virtual interface). 2: Rk4Integrator::reverse_sweep_rows.
inline constexpr int kInterfaceVersion = 2;

struct Info {
  int interface_version;
  const char* engine_build;  // ATTAIN_VERSION of the attain that built the library
  const char* compiler;      // __VERSION__ of the compiler that built it
  const char* model_struct;  // the struct's C++ name, for messages
};

}  // namespace attain::plugin

// `attain build-model` defines it to its own version; a library built otherwise
// says so, and no attain loads it.
#ifndef ATTAIN_PLUGIN_ENGINE_BUILD
#define ATTAIN_PLUGIN_ENGINE_BUILD "unknown (not built by attain build-model)"
#endif

#define ATTAIN_MODEL(Struct)                                                                                  \
  extern "C" __attribute__((visibility("default"))) const ::attain::plugin::Info* attain_plugin_info() {      \
    static const ::attain::plugin::Info info{::attain::plugin::kInterfaceVersion, ATTAIN_PLUGIN_ENGINE_BUILD, \
                                             __VERSION__, #Struct};                                           \
    return &info;                                                                                             \
  }                                                                                                           \
  extern "C" __attribute__((visibility("default"))) void attain_plugin_make_model(::attain::ModelPtr* out) {  \
    *out = ::attain::make_autodiff_model<Struct>();                                                           \
  }
