// libFuzzer target: `attain show` and `attain show --json` on any bytes: the
// results-file reader behind its seal (io/store/seal.hpp) and the journal reader
// (an interrupted run's FILE.partial, read through HDF5's checksummed newest format).
// Contract: a summary or an InputError (exit 2); another exception, a crash or a
// hang is a finding. Seed corpus: results files and a journal made by
// tests/fuzz/run.sh with the shipped specs.
#include <algorithm>
#include <cstdint>
#include <iostream>
#include <streambuf>

#include <CLI/CLI.hpp>
#include <H5Cpp.h>

#include "engine/errors.hpp"
#include "fuzz_input_file.hpp"
#include "io/cli/commands.hpp"

namespace {

struct NullBuffer : std::streambuf {
  int overflow(int c) override { return c; }
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static NullBuffer null;
  static std::streambuf* const quiet = [] {
    H5::Exception::dontPrint();
    std::cout.rdbuf(&null);
    std::cerr.rdbuf(&null);
    return &null;
  }();
  (void)quiet;
  const std::string& path = attain::fuzz::write_input(data, size, ".h5");
  for (const bool as_json : {false, true}) {
    CLI::App app{"attain"};
    attain::cli::add_show_command(app);
    std::vector<std::string> args{"show", path};
    if (as_json) args.emplace_back("--json");
    std::reverse(args.begin(), args.end());  // CLI11 takes them last first
    try {
      app.parse(args);
    } catch (const attain::InputError&) {
      // The documented answer to a damaged or foreign file.
    }
  }
  return 0;
}
