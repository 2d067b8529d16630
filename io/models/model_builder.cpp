#include "io/models/model_builder.hpp"

#include <fcntl.h>
#include <sys/prctl.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <vector>

#include "attain_version.hpp"
#include "engine/errors.hpp"
#include "io/models/installation.hpp"

namespace attain::model_build {

namespace {

namespace fs = std::filesystem;

std::string env_or(const char* name, const std::string& fallback) {
  const char* v = std::getenv(name);
  return v != nullptr && *v != '\0' ? v : fallback;
}

// The command that builds a model library, without its input and output.
std::vector<std::string> compile_command() {
  std::vector<std::string> cmd{env_or("ATTAIN_CXX", ATTAIN_CXX_COMPILER),
                               "-std=c++20",
                               "-O3",
                               "-DNDEBUG",
                               "-fPIC",
                               "-shared",
                               "-fvisibility=hidden",
                               "-I" + installation::headers().string(),
                               "-I" ATTAIN_EIGEN_INCLUDE_DIR,
                               "-DATTAIN_PLUGIN_ENGINE_BUILD=\"" + this_build().engine_build + "\""};
  return cmd;
}

volatile std::sig_atomic_t g_compile_interrupted = 0;
extern "C" void on_compile_signal(int signal) { g_compile_interrupted = signal; }

// The compile's time limit: ATTAIN_COMPILE_TIMEOUT seconds, default 600.
double compile_timeout_seconds() {
  const char* v = std::getenv("ATTAIN_COMPILE_TIMEOUT");
  if (v == nullptr || *v == '\0') return 600.0;
  char* end = nullptr;
  const double t = std::strtod(v, &end);
  if (end == v || *end != '\0' || !(t > 0.0) || !std::isfinite(t))
    throw InputError("ATTAIN_COMPILE_TIMEOUT", "'" + std::string(v) + "' is not a positive number of seconds");
  return t;
}

constexpr int kTimedOut = -2;
constexpr int kInterrupted = -3;

std::string seconds_text(double s) {
  std::ostringstream o;
  o << s;
  return o.str();
}

// Runs argv with stdout and stderr to `log`; returns the exit status (-1: could not
// start; kTimedOut: stopped after timeout_seconds; kInterrupted: stopped by a SIGINT or
// SIGTERM to attain, which then ends attain as the signal's own action does). The
// compiler runs in a process group of its own, so that the driver's cc1plus goes with
// it when it is stopped; a signal attain ignores (nohup) stays ignored.
int run(const std::vector<std::string>& argv, const std::string& log, double timeout_seconds) {
  // Everything the child needs, made before fork: it may only call async-signal-safe
  // functions (attain's other threads held locks at the fork).
  std::vector<char*> args;
  for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
  args.push_back(nullptr);
  struct sigaction catcher {
  }, old_int{}, old_term{};
  catcher.sa_handler = on_compile_signal;
  sigemptyset(&catcher.sa_mask);
  g_compile_interrupted = 0;
  sigaction(SIGINT, nullptr, &old_int);
  sigaction(SIGTERM, nullptr, &old_term);
  if (old_int.sa_handler != SIG_IGN) sigaction(SIGINT, &catcher, nullptr);
  if (old_term.sa_handler != SIG_IGN) sigaction(SIGTERM, &catcher, nullptr);
  const auto restore = [&] {
    sigaction(SIGINT, &old_int, nullptr);
    sigaction(SIGTERM, &old_term, nullptr);
  };
  const pid_t pid = fork();
  if (pid < 0) {
    restore();
    return -1;
  }
  if (pid == 0) {
    setpgid(0, 0);
    prctl(PR_SET_PDEATHSIG, SIGKILL);  // attain killed outright: the driver goes too
    signal(SIGINT, old_int.sa_handler == SIG_IGN ? SIG_IGN : SIG_DFL);
    signal(SIGTERM, old_term.sa_handler == SIG_IGN ? SIG_IGN : SIG_DFL);
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0600);
    if (fd < 0 || dup2(fd, STDOUT_FILENO) < 0 || dup2(fd, STDERR_FILENO) < 0) _exit(127);
    execvp(args[0], args.data());
    _exit(127);
  }
  setpgid(pid, pid);  // also here: whichever of the two runs first
  const auto t0 = std::chrono::steady_clock::now();
  int status = 0, outcome = 0;
  for (;;) {
    const pid_t done = waitpid(pid, &status, WNOHANG);
    if (done == pid) break;
    if (done < 0 && errno != EINTR) {
      outcome = -1;
      break;
    }
    const bool late = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() > timeout_seconds;
    if (late || g_compile_interrupted != 0) {
      kill(-pid, SIGKILL);
      while (waitpid(pid, &status, 0) < 0 && errno == EINTR) {
      }
      outcome = g_compile_interrupted != 0 ? kInterrupted : kTimedOut;
      break;
    }
    timespec pause{0, 10'000'000};
    nanosleep(&pause, nullptr);
  }
  restore();
  if (g_compile_interrupted != 0) {
    raise(g_compile_interrupted);  // the signal's own action, now restored (it ends attain unless handled)
    return kInterrupted;
  }
  if (outcome != 0) return outcome;
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// The compiler's first error lines (with their context lines dropped): what a
// user needs, instead of the whole log.
std::string first_errors(const std::string& log, int most = 4) {
  std::ifstream in(log);
  std::string line, out;
  int found = 0;
  while (std::getline(in, line) && found < most)
    if (line.find("error") != std::string::npos) {
      out += "\n  " + line;
      ++found;
    }
  return out;
}

std::uint64_t fnv1a(const std::string& text) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : text) {
    h ^= c;
    h *= 1099511628211ull;
  }
  return h;
}

}  // namespace

PluginBuild this_build() { return {ATTAIN_VERSION "+headers." ATTAIN_HEADERS_HASH, __VERSION__}; }

std::string cache_folder() {
  if (const char* dir = std::getenv("ATTAIN_CACHE_DIR"); dir != nullptr && *dir != '\0') return dir;
  if (const char* xdg = std::getenv("XDG_CACHE_HOME"); xdg != nullptr && *xdg != '\0')
    return std::string(xdg) + "/attain";
  if (const char* home = std::getenv("HOME"); home != nullptr && *home != '\0')
    return std::string(home) + "/.cache/attain";
  return (fs::temp_directory_path() / ("attain-cache-" + std::to_string(getuid()))).string();
}

void build_library(const std::string& source, const std::string& output, std::string log) {
  std::error_code ec;
  if (!fs::is_regular_file(source, ec)) throw InputError("build-model: no such file '" + source + "'");
  // Before the compiler runs: its failure to write would read as "cannot run the compiler".
  const fs::path folder = fs::path(output).parent_path();
  if (!folder.empty() && !fs::is_directory(folder, ec))
    throw InputError("-o", "build-model: the folder '" + folder.string() + "' of '" + output + "' does not exist");
  const std::string tmp = output + ".building." + std::to_string(getpid());
  if (log.empty()) log = output + ".log";
  std::vector<std::string> cmd = compile_command();
  cmd.insert(cmd.end(), {source, "-o", tmp});
  const double limit = compile_timeout_seconds();
  const int status = run(cmd, log, limit);
  if (status != 0) {
    fs::remove(tmp, ec);
    if (status == kInterrupted) throw CompileError("'" + source + "': the compile was stopped by a signal");
    if (status == kTimedOut)
      throw CompileError("'" + source + "' was still compiling after " + seconds_text(limit) +
                         " s, the limit (ATTAIN_COMPILE_TIMEOUT): stopped; make the model smaller, or allow longer");
    if (status == 127 || status < 0)
      throw InputError("build-model: cannot run the compiler '" + cmd.front() + "' (set ATTAIN_CXX to one)");
    throw CompileError("'" + source + "' does not compile:" + first_errors(log) + "\n  (the whole log: " + log + ")");
  }
  fs::rename(tmp, output, ec);
  if (ec) throw IoError("cannot move the built library to '" + output + "': " + ec.message());
  fs::remove(log, ec);
}

namespace {

std::string file_bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string hex64(std::uint64_t v) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(v));
  return text;
}

// Libraries in the cache are loaded and run: refuse a folder, or a library in it, that
// someone else owns or may write to (a planted library), as ssh does for its keys —
// on every use, not only when compiling.
void require_only_yours(const fs::path& path, const std::string& what) {
  struct stat st {};
  if (::lstat(path.c_str(), &st) != 0) return;  // not there: nothing to trust yet
  const bool folder = S_ISDIR(st.st_mode);
  // A file in a folder only you can enter and write to is safe whatever its own mode (a
  // umask of 002 makes it group-writable): what matters is that it is yours, and a file.
  const bool writable_by_others = folder && (st.st_mode & (S_IWGRP | S_IWOTH)) != 0;
  if ((!folder && !S_ISREG(st.st_mode)) || st.st_uid != getuid() || writable_by_others)
    throw InputError(what + " '" + path.string() + "' is not a " + (folder ? "folder" : "file") +
                     " of yours that only you can write to: fix its owner and mode (chmod " + (folder ? "700" : "600") +
                     "), or set ATTAIN_CACHE_DIR");
}

}  // namespace

std::string cached_library(const std::string& source_text, const std::string& model_name, bool* compiled) {
  std::string key_text = source_text + '\n' + this_build().engine_build + '\n' + __VERSION__;
  for (const auto& a : compile_command()) key_text += '\n' + a;
  char hash[17];
  std::snprintf(hash, sizeof hash, "%016llx", static_cast<unsigned long long>(fnv1a(key_text)));
  const fs::path dir = fs::path(cache_folder()) / "models";
  const fs::path library = dir / (model_name + "-" + hash + ".so");
  std::error_code ec;
  if (compiled != nullptr) *compiled = false;
  // A cached library is used only when the folder and the file are this user's alone and
  // its bytes are the ones built (the digest written beside it then): one cut short or
  // changed since is built again.
  const fs::path digest = library.string() + ".digest";
  require_only_yours(dir, "the model cache");
  if (fs::is_regular_file(library, ec)) {
    require_only_yours(library, "the cached model library");
    if (file_bytes(digest) == hex64(fnv1a(file_bytes(library)))) return library.string();
    std::cerr << "attain: the cached model library '" << library.string()
              << "' is not what was built (cut short or changed since): building it again\n";
    fs::remove(library, ec);
  }
  if (!fs::exists(dir, ec)) {
    fs::create_directories(dir, ec);
    fs::permissions(dir, fs::perms::owner_all, ec);  // 0700: only this user's libraries in it
  }
  if (ec) throw InputError("cannot create the model cache '" + dir.string() + "': " + ec.message());
  require_only_yours(dir, "the model cache");  // again, now that it exists
  const fs::path source = dir / (model_name + "-" + hash + ".cpp");
  {
    const std::string tmp = source.string() + "." + std::to_string(getpid());
    std::ofstream out(tmp);
    out << source_text;
    if (!out) throw InputError("cannot write to the model cache '" + dir.string() + "'");
    out.close();
    fs::rename(tmp, source, ec);
  }
  std::cerr << "attain: compiling the model '" << model_name << "' (once; cached after; at most "
            << seconds_text(compile_timeout_seconds()) << " s: ATTAIN_COMPILE_TIMEOUT)" << std::endl;
  build_library(source.string(), library.string(), source.string() + ".log");
  {
    const std::string tmp = digest.string() + "." + std::to_string(getpid());
    std::ofstream(tmp, std::ios::binary | std::ios::trunc) << hex64(fnv1a(file_bytes(library)));
    fs::rename(tmp, digest, ec);
    if (ec) throw IoError("cannot write the digest '" + digest.string() + "': " + ec.message());
  }
  if (compiled != nullptr) *compiled = true;
  return library.string();
}

ModelLoader loader() {
  ModelLoader l;
  l.library = [](const std::string& path) { return load_model_library(path, this_build()); };
  l.inline_source = [](const std::string& source, const std::string& model_name) {
    bool compiled = false;
    const auto t0 = std::chrono::steady_clock::now();
    std::string library;
    try {
      library = cached_library(source, model_name, &compiled);
    } catch (const CompileError& e) {
      throw ModelDoesNotCompile(e.what());
    }
    if (compiled)
      std::cerr << "attain: compiled the inline model '" << model_name << "' in "
                << std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count() << " s (cached as "
                << library << ")\n";
    return load_model_library(library, this_build());
  };
  return l;
}

}  // namespace attain::model_build
