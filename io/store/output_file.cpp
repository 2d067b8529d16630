#include "io/store/output_file.hpp"

#include <fcntl.h>
#include <signal.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "engine/errors.hpp"
#include "io/store/seal.hpp"

namespace attain::store {

void refuse_output_over_inputs(const std::string& output, const std::vector<std::string>& inputs,
                               const std::string& option) {
  namespace fs = std::filesystem;
  for (const std::string& input : inputs) {
    if (input.empty()) continue;
    for (const std::string& written : {output, output + ".partial"}) {
      std::error_code ec;
      if (fs::equivalent(written, input, ec) && !ec)
        throw InputError(option, "'" + output + "'" + (written == output ? "" : "'s journal '" + written + "'") +
                                     " is '" + input + "', which this run reads: write the results elsewhere");
    }
  }
}

void write_text_output(const std::string& path, const std::string& text, const std::string& option) {
  struct stat st {
  }, target{};
  // A link to a terminal, pipe or device (/dev/stdout) is no file to destroy: followed.
  const bool stream = ::stat(path.c_str(), &target) == 0 && (S_ISCHR(target.st_mode) || S_ISFIFO(target.st_mode));
  const bool link = !stream && ::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode);
  const int fd =
      link ? -1 : ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | (stream ? 0 : O_NOFOLLOW) | O_CLOEXEC, 0644);
  if (link || (fd < 0 && errno == ELOOP))
    throw InputError(option, "'" + path +
                                 "' is a symbolic link: attain writes no output through a link (its target "
                                 "is left as it is); remove the link, or write elsewhere");
  if (fd < 0) throw IoError("cannot open output file '" + path + "' for writing: " + std::strerror(errno));
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int e = errno;
      ::close(fd);
      throw IoError("writing '" + path + "' failed: " + std::strerror(e));
    }
    done += static_cast<std::size_t>(n);
  }
  if (::close(fd) != 0) throw IoError("writing '" + path + "' failed: " + std::strerror(errno));
}

namespace {

// A symbolic link where a run writes (the output, its journal, lock or temporary) would
// have the write land on its target: a planted link to the spec or a results file
// would destroy it. attain writes none through a link.
void refuse_symbolic_link(const std::string& path, const std::string& output) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) == 0 && S_ISLNK(st.st_mode))
    throw InputError("-o", "'" + path + "' is a symbolic link, and attain writes '" + output +
                               "' and its journal, lock and temporary files only as files of their own: "
                               "remove the link, or write elsewhere");
}

// The temporaries OUT.h5.tmp.PID of runs on this output that died while writing their
// results (a kill in the final write): their process is gone, and a run on the output
// holds its lock, so nothing else is writing them. Removed (unlink: a link, not its target).
void remove_stale_temporaries(const std::string& output) {
  namespace fs = std::filesystem;
  const fs::path out(output);
  const fs::path folder = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const std::string prefix = out.filename().string() + ".tmp.";
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(folder, ec)) {
    const std::string name = entry.path().filename().string();
    if (name.size() <= prefix.size() || name.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string pid = name.substr(prefix.size());
    if (pid.size() > 9 || pid.find_first_not_of("0123456789") != std::string::npos) continue;
    const auto id = static_cast<pid_t>(std::stol(pid));
    if (id == ::getpid() || ::kill(id, 0) == 0 || errno != ESRCH) continue;  // alive, or not ours to judge
    std::error_code gone;
    fs::remove(entry.path(), gone);
  }
}

}  // namespace

OutputLock::OutputLock(const std::string& output) : path_(output + ".lock") {
  for (const std::string& written : {output, output + ".partial", output + ".partial.new", path_})
    refuse_symbolic_link(written, output);
  for (;;) {
    // O_NOFOLLOW: a link planted between the check above and here is not followed either.
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC | O_NOFOLLOW, 0644);
    if (fd_ < 0 && errno == ELOOP) refuse_symbolic_link(path_, output);
    if (fd_ < 0) throw InputError("cannot write output file '" + output + "': " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      const int why = errno;
      if (why != EWOULDBLOCK) return;  // no flock here: unlocked, as before
      char pid[32] = {};
      const ssize_t got = ::pread(fd_, pid, sizeof pid - 1, 0);
      ::close(fd_);
      fd_ = -1;
      std::string holder = got > 0 ? std::string(pid, static_cast<std::size_t>(got)) : std::string();
      while (!holder.empty() && (holder.back() == '\n' || holder.back() == ' ')) holder.pop_back();
      throw InputError("-o", "'" + output + "' is being written by another attain run" +
                                 (holder.empty() ? std::string() : " (process " + holder + ")") + ", which holds '" +
                                 path_ + "': wait for it to finish, or stop it and --resume");
    }
    // Locked; but the holder before us may have removed the file between our
    // open and our lock: then the lock is on a file nobody else will see. Again.
    struct stat held {
    }, named{};
    if (::fstat(fd_, &held) == 0 && ::stat(path_.c_str(), &named) == 0 && held.st_ino == named.st_ino &&
        held.st_dev == named.st_dev)
      break;
    ::close(fd_);
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // The pid is for the message of a second run only; the lock holds without it.
  }
}

OutputLock::~OutputLock() {
  if (fd_ < 0) return;
  ::unlink(path_.c_str());  // while still holding the lock: see the constructor
  ::close(fd_);
}

OutputFile::OutputFile(std::string path, bool overwrite) : path_(std::move(path)) {
  namespace fs = std::filesystem;
  if (path_.empty()) throw InputError("no output file given (-o FILE)");
  std::error_code ec;
  if (fs::is_directory(path_, ec)) throw InputError("output path '" + path_ + "' is a directory");
  if (fs::exists(path_, ec) && !overwrite)
    throw InputError("output file '" + path_ + "' exists; pass --overwrite to replace it");
  tmp_ = path_ + ".tmp." + std::to_string(::getpid());
  remove_stale_temporaries(path_);
  refuse_symbolic_link(path_, path_);
  refuse_symbolic_link(tmp_, path_);
  // Probe now that the folder takes a file, so a bad path fails before any work;
  // the temporary itself is written only at the end. Exclusive and not through a link:
  // whatever sits at the temporary's name is not ours to truncate.
  const int fd = ::open(tmp_.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0 && errno == EEXIST)
    throw InputError("-o",
                     "'" + tmp_ + "' exists (left by a run of the same process id?): remove it, or write elsewhere");
  if (fd < 0) throw InputError("cannot write output file '" + path_ + "': " + std::strerror(errno));
  ::close(fd);
  std::remove(tmp_.c_str());
}

OutputFile::~OutputFile() {
  if (!committed_) std::remove(tmp_.c_str());
}

void OutputFile::commit() {
  // Sealed here, when every HDF5 handle of the writer is gone and the bytes are final.
  seal_results_file(tmp_);
  if (std::rename(tmp_.c_str(), path_.c_str()) != 0)
    throw IoError("cannot move '" + tmp_ + "' to '" + path_ + "': " + std::strerror(errno));
  committed_ = true;
}

}  // namespace attain::store
