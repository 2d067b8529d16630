// Small parsers shared by the CLI commands; each error names what it rejects.
#pragma once

#include <string>
#include <vector>

#include "engine/model/model_info.hpp"
#include "io/spec/toml_reader.hpp"

namespace attain::cli {

// The model's default parameters with NAME=VALUE overrides applied.
std::vector<double> parameters_with_overrides(const ModelInfo& info, const std::vector<std::string>& overrides);

// A strict number: the whole text must parse and be finite (the spec reader's, for data too).
using spec::parse_number;

// N rows of m comma-separated numbers (an optional non-numeric header row first).
std::vector<double> read_controls_csv(const std::string& path, int intervals, int m);

// --threads as given: kEveryCore (not given) is every core; else 1 … 4096, or an
// InputError naming --threads (0 and negatives are refused, not read as "all").
inline constexpr int kEveryCore = -2147483647;
int resolve_threads(int requested);

// "line 12: 'points = 64' in the spec given now, 'points = 32' in the spec of the
// interrupted run": the first difference between two spec texts, or "" when equal.
std::string first_difference(const std::string& now, const std::string& stored);

}  // namespace attain::cli
