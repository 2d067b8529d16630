// libFuzzer target: the data reader (CSV observations, `[data] file = …`), for
// every built-in model's header. Contract: any bytes give observations or an
// InputError. Seed corpus: tests/fuzz/corpus/data (written by attain itself).
#include <cstdint>
#include <string>
#include <vector>

#include "engine/errors.hpp"
#include "fuzz_input_file.hpp"
#include "io/data/observations.hpp"
#include "io/spec/identify_spec.hpp"
#include "models/registry.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const auto models = [] {
    std::vector<attain::ModelPtr> m;
    for (const std::string& name : attain::ModelRegistry::builtin().names())
      m.push_back(attain::ModelRegistry::builtin().create(name));
    return m;
  }();
  const std::string& path = attain::fuzz::write_input(data, size, ".csv");
  for (const attain::ModelPtr& model : models) {
    try {
      (void)attain::data::read_observations_csv(path, model->info());
    } catch (const attain::InputError&) {
      // The documented answer to bad data (most inputs fit one model's header at most).
    }
  }
  return 0;
}
