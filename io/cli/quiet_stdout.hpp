// Keeps the Fortran optimiser's stray prints out of attain's standard output.
#pragma once

#include <fcntl.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>
#include <string>

namespace attain::cli {

// L-BFGS-B 3.0 writes a few diagnostics ("ascent direction in projection ...") to
// Fortran unit 6 whatever iprint says. While this guard lives, descriptor 1 goes to
// /dev/null (it stays there: gfortran flushes its buffer at exit) and attain's own
// output goes through a saved copy of the real standard output.
class QuietFortranStdout {
 public:
  QuietFortranStdout() {
    std::fflush(stdout);
    std::cout.flush();
    saved_ = ::dup(STDOUT_FILENO);
    const int null = ::open("/dev/null", O_WRONLY);
    if (saved_ >= 0 && null >= 0) ::dup2(null, STDOUT_FILENO);
    if (null >= 0) ::close(null);
  }
  QuietFortranStdout(const QuietFortranStdout&) = delete;
  QuietFortranStdout& operator=(const QuietFortranStdout&) = delete;
  // Descriptor 1 stays on /dev/null (the Fortran runtime's buffer); the copy goes (a host
  // that runs many commands, the Python module, would run out of descriptors).
  ~QuietFortranStdout() {
    if (saved_ >= 0) ::close(saved_);
  }
  void print(const std::string& text) const {
    const int fd = saved_ >= 0 ? saved_ : STDOUT_FILENO;
    std::size_t done = 0;
    while (done < text.size()) {
      const ssize_t k = ::write(fd, text.data() + done, text.size() - done);
      if (k <= 0) break;
      done += static_cast<std::size_t>(k);
    }
  }

 private:
  int saved_ = -1;
};

}  // namespace attain::cli
