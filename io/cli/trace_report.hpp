// `attain show FILE --trace ID`: one task's per-iteration trace, read from any
// results file by its row group's `columns` table (the id is the first column,
// the trace the ragged `trace` column), and printed as the thesis's Tables 3.1,
// 3.2 and 4.3 list a solve's iterations.
#pragma once

#include <H5Cpp.h>

#include <nlohmann/json.hpp>
#include <ostream>
#include <string>
#include <vector>

namespace attain::cli {

struct TaskTraceTable {
  std::string group;      // "/sweep", "/identify", "/profile" or "/policy/tasks"
  std::string id_column;  // "task_id", "start_id", "point_id"
  int id = 0;
  std::vector<std::pair<std::string, std::string>> row;  // the task's own numbers, as printed
  std::vector<std::string> fields;                       // of an entry; alpha_j named by the file's parameter names
  std::vector<double> entries;                           // entries × fields.size()
  bool traced = true;                                    // false: the run kept no traces (--no-trace)
};

// InputError when the file's kind has no task rows, or no row has that id.
TaskTraceTable read_task_trace(const H5::H5File& f, const std::string& kind, int id);
TaskTraceTable read_task_trace(const std::string& path, const std::string& kind, int id);

// Every entry, or with every > 1 each solve's first, every `every`-th and last.
void print_task_trace(std::ostream& os, const TaskTraceTable& t, int every);
nlohmann::ordered_json task_trace_json(const TaskTraceTable& t);

}  // namespace attain::cli
