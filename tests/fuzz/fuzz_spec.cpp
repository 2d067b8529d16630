// libFuzzer target: the spec reader (TOML, every table, every key's validation),
// as `attain sweep` and `attain identify` read a spec. Contract: any bytes give a
// spec or an InputError; anything else (a crash, another exception, a hang) is a
// finding. Seed corpus: specs/*.toml (tests/fuzz/run.sh).
//
// An inline model's table is read, its expressions parsed and its C++ generated; the
// built-in registry has no loader, so it is then refused (an InputError) rather than
// compiled (tests/cli/model_plugins_test.cpp covers the build). Left out, because it is slow
// on purpose rather than fragile: data synthesis of 10^4 samples or more (integrated at
// rtol 1e-12).
#include <cctype>
#include <cstdint>
#include <string>
#include <string_view>

#include "engine/errors.hpp"
#include "io/data/observations.hpp"
#include "io/spec/identify_spec.hpp"
#include "io/spec/sweep_spec.hpp"
#include "models/registry.hpp"

namespace {

bool slow_on_purpose(const std::string& text) {
  // A scan, not a parse: toml11 recurses (the reader checks the nesting first).
  for (std::size_t at = text.find("samples"); at != std::string::npos; at = text.find("samples", at + 1)) {
    std::size_t k = at + 7;
    while (k < text.size() && (text[k] == ' ' || text[k] == '\t' || text[k] == '=' || text[k] == '"')) ++k;
    std::size_t digits = 0;
    while (k + digits < text.size() &&
           (std::isdigit(static_cast<unsigned char>(text[k + digits])) || text[k + digits] == '_'))
      ++digits;
    if (digits > 4 || (k < text.size() && (text[k] == '+' || text[k] == '0'))) return true;  // 10^4 or more, or odd
  }
  return false;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  std::string text(reinterpret_cast<const char*>(data), size);
  if (slow_on_purpose(text)) return 0;
  const attain::ModelRegistry& registry = attain::ModelRegistry::builtin();
  const bool identify = text.find("[estimate]") != std::string::npos || text.find("[data]") != std::string::npos;
  try {
    if (identify)
      (void)attain::data::read_identify_study_text("fuzz.toml", text, registry);
    else
      (void)attain::spec::read_sweep_spec_text("fuzz.toml", text, registry);
  } catch (const attain::InputError&) {
    // The documented answer to bad input.
  }
  return 0;
}
