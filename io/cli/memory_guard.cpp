#include "io/cli/memory_guard.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>

#include "engine/errors.hpp"

namespace attain::cli {

double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 8e9;
}

std::string format_bytes(double bytes) {
  const char* units[] = {"bytes", "kB", "MB", "GB", "TB", "PB", "EB"};
  int u = 0;
  while (bytes >= 1000.0 && u < 6) {
    bytes /= 1000.0;
    ++u;
  }
  char text[64];
  std::snprintf(text, sizeof text, bytes < 10 ? "%.1f %s" : "%.0f %s", bytes, units[u]);
  return text;
}

void check_memory(const MemoryEstimate& e, bool allow_large) {
  const double limit = 0.5 * physical_memory_bytes();
  if (allow_large || !(e.bytes > limit)) return;
  throw InputError("--allow-large", "the run needs about " + format_bytes(e.bytes) + " of memory (" + e.made_of +
                                        "), more than half of this machine's " + format_bytes(physical_memory_bytes()) +
                                        ": lower " + e.lower + ", or pass --allow-large to run it anyway");
}

}  // namespace attain::cli
