// attain._core: attain's command line run inside the Python process (python/attain/).
// The commands are the CLI's own (io/cli/entry.hpp), so a sweep from Python is the
// CLI's sweep to the bit; what this adds is what a host process needs around them:
//   - the GIL released while the engine runs, a progress callback with it taken again;
//   - descriptors 1 and 2 kept: the CLI sends 1 to /dev/null for good around the Fortran
//     optimiser (io/cli/quiet_stdout.hpp), which would silence Python's print after it;
//     captured to files while the command runs, for the Python side to show or raise;
//   - the SIGINT and SIGTERM handlers kept: a journaled run installs its own (a clean
//     stop that keeps the journal); Python's are put back after the command.
#include <fcntl.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <stdexcept>
#include <thread>
#include <iostream>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "attain_version.hpp"
#include "io/cli/entry.hpp"
#include "io/cli/interrupt.hpp"
#include "io/cli/progress.hpp"

namespace py = pybind11;

namespace {

// Descriptors 1 and 2 as they were before the command; while it runs, each goes to an
// unlinked temporary file when capturing.
class KeptDescriptors {
 public:
  explicit KeptDescriptors(bool capture) {
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    for (int k = 0; k < 2; ++k) {
      saved_[k] = ::dup(k + 1);
      // Redirected only when it can be put back (a failed dup: that stream is not captured).
      if (capture && saved_[k] >= 0) {
        files_[k] = std::tmpfile();
        if (files_[k] != nullptr && ::dup2(::fileno(files_[k]), k + 1) < 0) {
          std::fclose(files_[k]);
          files_[k] = nullptr;
        }
      }
    }
  }
  KeptDescriptors(const KeptDescriptors&) = delete;
  KeptDescriptors& operator=(const KeptDescriptors&) = delete;
  ~KeptDescriptors() { restore(); }

  // Calls f with 1 and 2 as they were before the command (a progress callback's print
  // reaches the user, not the captured report), then puts back what they were (the
  // capture, or /dev/null where the Fortran guard has sent 1).
  template <class F>
  void with_original(F f) {
    std::fflush(nullptr);
    int during[2];
    for (int k = 0; k < 2; ++k) {
      during[k] = ::dup(k + 1);
      if (during[k] >= 0 && saved_[k] >= 0) ::dup2(saved_[k], k + 1);  // only what can be put back
    }
    f();
    std::fflush(nullptr);
    for (int k = 0; k < 2; ++k) {
      if (during[k] >= 0) {
        ::dup2(during[k], k + 1);
        ::close(during[k]);
      }
    }
  }

  // Puts 1 and 2 back; what went to them meanwhile (when capturing).
  std::pair<std::string, std::string> restore() {
    std::cout.flush();
    std::cerr.flush();
    std::fflush(nullptr);
    std::string text[2];
    for (int k = 0; k < 2; ++k) {
      if (saved_[k] >= 0) {
        ::dup2(saved_[k], k + 1);
        ::close(saved_[k]);
        saved_[k] = -1;
      }
      if (files_[k] != nullptr) {
        std::rewind(files_[k]);
        char buffer[4096];
        std::size_t n = 0;
        while ((n = std::fread(buffer, 1, sizeof buffer, files_[k])) > 0) text[k].append(buffer, n);
        std::fclose(files_[k]);
        files_[k] = nullptr;
      }
    }
    return {text[0], text[1]};
  }

 private:
  int saved_[2] = {-1, -1};
  std::FILE* files_[2] = {nullptr, nullptr};
};

// The SIGINT and SIGTERM actions as they were before the command (Python's).
class KeptSignalActions {
 public:
  KeptSignalActions() {
    sigaction(SIGINT, nullptr, &saved_[0]);
    sigaction(SIGTERM, nullptr, &saved_[1]);
  }
  KeptSignalActions(const KeptSignalActions&) = delete;
  KeptSignalActions& operator=(const KeptSignalActions&) = delete;
  ~KeptSignalActions() {
    sigaction(SIGINT, &saved_[0], nullptr);
    sigaction(SIGTERM, &saved_[1], nullptr);
  }

 private:
  struct sigaction saved_[2]{};
};

// One command at a time in the process (the CLI's state is the process's: the command line,
// the stop flag, descriptors 1 and 2): a call from a second Python thread waits. A call from
// a progress callback would wait for the command that waits for the callback: refused.
std::mutex g_one_command;
std::atomic<std::thread::id> g_callback_thread{};  // the thread inside a progress callback

// The listener is the command's: cleared however the command ends.
struct ListenerGuard {
  ListenerGuard() = default;
  ListenerGuard(const ListenerGuard&) = delete;
  ListenerGuard& operator=(const ListenerGuard&) = delete;
  ~ListenerGuard() { attain::cli::set_progress_listener({}); }
};

// Runs one command line; returns (exit code, its stdout, its stderr, the callback's
// exception or None). A callback that raises stops the run as SIGINT does.
py::tuple run(const std::vector<std::string>& args, const py::object& progress, bool capture) {
  if (g_callback_thread.load() == std::this_thread::get_id())
    throw std::runtime_error("attain commands cannot be run from a progress callback");
  std::unique_lock<std::mutex> one(g_one_command, std::defer_lock);
  {
    py::gil_scoped_release released;  // the command under way may need the GIL for its callback
    one.lock();
  }
  std::vector<std::string> words{"attain"};
  words.insert(words.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& w : words) argv.push_back(w.data());
  argv.push_back(nullptr);

  std::optional<py::error_already_set> callback_error;
  attain::cli::Outcome outcome;
  std::pair<std::string, std::string> text;
  {
    KeptSignalActions signals;
    KeptDescriptors descriptors(capture);
    ListenerGuard listener;
    if (!progress.is_none()) {
      attain::cli::set_progress_listener([&](const attain::cli::Progress& p) {
        py::gil_scoped_acquire gil;
        if (callback_error) return;
        descriptors.with_original([&] {
          try {
            py::dict d;
            d["done"] = p.done;
            d["expected"] = p.expected;
            d["failed"] = p.failed;
            d["best"] = p.best;
            d["elapsed"] = p.elapsed_seconds;
            d["finished"] = p.finished;
            g_callback_thread = std::this_thread::get_id();
            progress(d);
            g_callback_thread = std::thread::id{};
            py::module_::import("sys").attr("stdout").attr("flush")();
            py::module_::import("sys").attr("stderr").attr("flush")();
          } catch (py::error_already_set& e) {
            g_callback_thread = std::thread::id{};
            callback_error.emplace(std::move(e));
            attain::cli::request_stop(SIGINT);
          }
        });
      });
    }
    attain::cli::clear_interrupt();
    {
      py::gil_scoped_release released;
      outcome = attain::cli::run_command_line(static_cast<int>(words.size()), argv.data());
    }
    text = descriptors.restore();
  }
  py::object error = py::none();
  if (callback_error) error = callback_error->value();
  return py::make_tuple(outcome.code, py::bytes(text.first), py::bytes(text.second), error, outcome.skip_hdf5_teardown);
}

}  // namespace

PYBIND11_MODULE(_core, m) {
  m.doc() = "attain's command line, run in this process (use the functions of the attain package)";
  m.attr("version") = ATTAIN_VERSION;
  m.def("run", &run, py::arg("args"), py::arg("progress") = py::none(), py::arg("capture") = true,
        "Run `attain ARGS...` here: (exit code, stdout bytes, stderr bytes, the progress callback's exception, "
        "whether HDF5 may be left in a bad state)");
}
