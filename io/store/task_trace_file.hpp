// One task's per-iteration trace, read from any results file by its row group's
// `columns` table (the id is the first column, the trace the ragged `trace` column):
// what `attain show FILE --trace ID` prints (io/cli/trace_report).
#pragma once

#include <H5Cpp.h>

#include <string>
#include <utility>
#include <vector>

namespace attain::store {

struct TaskTraceTable {
  std::string group;      // "/sweep", "/identify", "/profile" or "/policy/tasks"
  std::string id_column;  // "task_id", "start_id", "point_id"
  int id = 0;
  std::vector<std::pair<std::string, std::string>> row;  // the task's own numbers, as printed
  std::vector<std::string> fields;                       // of an entry; alpha_j named by the file's parameter names
  std::vector<double> entries;                           // entries × fields.size()
  bool traced = true;                                    // false: the run kept no traces (--no-trace)
};

// InputError (naming --trace) when the file's kind has no task rows, or no row has that id.
TaskTraceTable read_task_trace(const H5::H5File& f, const std::string& kind, int id);
TaskTraceTable read_task_trace(const std::string& path, const std::string& kind, int id);

}  // namespace attain::store
