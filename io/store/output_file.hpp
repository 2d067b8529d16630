// An output file that appears only when complete: the run writes to a temporary
// name in the same folder and renames it over the target at the end, so an
// existing file is never left half-written and a failed run leaves nothing.
#pragma once

#include <string>
#include <vector>

namespace attain::store {

// Refuses (InputError naming -o) an output whose path, or whose journal's
// (path + ".partial"), is one of the files the run reads: `-o spec.toml
// --overwrite` must not replace the spec. Call before anything is written.
// `option` names the output's option in the error (-o, --csv).
void refuse_output_over_inputs(const std::string& output, const std::vector<std::string>& inputs,
                               const std::string& option = "-o");

// Writes `text` as the file `path` (a CSV of `policy --csv`, `simulate -o`):
// created or truncated, never through a symbolic link (refused, InputError naming
// `option`; O_NOFOLLOW, so a link planted after the check is not followed either).
void write_text_output(const std::string& path, const std::string& text, const std::string& option);

// Holds OUTPUT.lock (flock) for the life of a run that writes OUTPUT: a second
// run on the same output at once, which would resume from, overwrite or delete the
// first one's journal under it, is refused with the holder's process id. The lock
// file goes when the run ends; after a kill -9 the kernel drops the lock and the
// next run takes the file over. Where the file system has no flock (some NFS), the
// run goes on unlocked.
class OutputLock {
 public:
  explicit OutputLock(const std::string& output);
  ~OutputLock();
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;

 private:
  std::string path_;
  int fd_ = -1;
};

class OutputFile {
 public:
  // Refuses (InputError) when `path` exists and !overwrite, or its folder is not
  // writable; the check happens now, before any work.
  OutputFile(std::string path, bool overwrite);
  ~OutputFile();  // removes the temporary file unless commit() ran
  OutputFile(const OutputFile&) = delete;
  OutputFile& operator=(const OutputFile&) = delete;

  [[nodiscard]] const std::string& temporary_path() const { return tmp_; }
  [[nodiscard]] const std::string& path() const { return path_; }
  void commit();  // seals the complete file (store/seal.hpp), then renames it onto path atomically

 private:
  std::string path_, tmp_;
  bool committed_ = false;
};

}  // namespace attain::store
