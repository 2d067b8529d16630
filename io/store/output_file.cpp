#include "io/store/output_file.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "engine/errors.hpp"
#include "io/store/seal.hpp"

namespace attain::store {

void refuse_output_over_inputs(const std::string& output, const std::vector<std::string>& inputs) {
  namespace fs = std::filesystem;
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    for (const std::string& written : {output, output + ".partial"}) {
      std::error_code ec;
      if (fs::equivalent(written, input, ec) && !ec)
        throw InputError("-o", "'" + output + "'" + (written == output ? "" : "'s journal '" + written + "'") +
                                   " is '" + input + "', which this run reads: write the results elsewhere");
    }
  }
}

OutputFile::OutputFile(std::string path, bool overwrite) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  if (path_.empty()) throw InputError("no output file given (-o FILE)");
  std::error_code ec;
  if (fs::is_directory(path_, ec)) throw InputError("output path '" + path_ + "' is a directory");
  if (fs::exists(path_, ec) && !overwrite)
    throw InputError("output file '" + path_ + "' exists; pass --overwrite to replace it");
  tmp_ = path_ + ".tmp." + std::to_string(::getpid());
  // Probe now that the folder takes a file, so a bad path fails before any work;
  // the temporary itself is written only at the end.
  FILE* f = std::fopen(tmp_.c_str(), "wb");
  if (f == nullptr)
    throw InputError("cannot write output file '" + path_ + "': " + std::strerror(errno));
  std::fclose(f);
  std::remove(tmp_.c_str());
}

OutputFile::~OutputFile() {
  if (!committed_) std::remove(tmp_.c_str());
}

void OutputFile::commit() {
  // Sealed here, when every HDF5 handle of the writer is gone and the bytes are final.
  seal_results_file(tmp_);
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw std::runtime_error("cannot move '" + tmp_ + "' to '" + path_ + "': " + std::strerror(errno));
  committed_ = true;
}

}  // namespace attain::store
