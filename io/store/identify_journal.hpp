// The journal of a running identification: OUT.h5.partial, one row per finished
// start, appended and flushed at once by one writer (SWMR, as the sweep's journal).
#pragma once

#include <string>
#include <vector>

#include "sweeps/multistart.hpp"

namespace attain::store {

struct IdentifyJournalHeader {
  std::string spec_text;
  std::string model;
  std::string method;
  int num_parameters = 0;
};

class IdentifyJournal {
 public:
  IdentifyJournal(const std::string& path, const IdentifyJournalHeader& header,
                  const std::vector<StartResult>& initial = {});
  ~IdentifyJournal();
  IdentifyJournal(const IdentifyJournal&) = delete;
  IdentifyJournal& operator=(const IdentifyJournal&) = delete;

  void append(const StartResult& r);
  void close();

  struct Contents {
    IdentifyJournalHeader header;
    std::vector<StartResult> starts;  // in the order they finished
  };
  static Contents read(const std::string& path);

 private:
  long long file_ = -1;
  IdentifyJournalHeader header_;
  unsigned long long rows_ = 0;
};

}  // namespace attain::store
