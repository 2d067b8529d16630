// Reading a TOML spec so that every error names the file, the line, the table and
// the key: wrong types, non-finite numbers, missing keys and — once a table has
// been read — any key nobody asked for (a misspelling, with a suggestion).
#pragma once

#include <memory>
#include <optional>
#include <set>
#include <string>
#include <toml.hpp>
#include <utility>
#include <vector>

#include "engine/errors.hpp"

namespace attain::spec {

class TableReader {
 public:
  TableReader(const toml::value& table, std::string name, std::shared_ptr<const std::string> file);

  [[nodiscard]] bool has(const std::string& key) const;
  [[nodiscard]] bool is_table(const std::string& key) const;
  // The raw value of a key (marked as read), for readers of structured values.
  const toml::value& value(const std::string& key) { return get(key); }
  [[nodiscard]] const std::string& file() const { return *file_; }
  [[nodiscard]] const std::string& name() const { return name_; }
  double number(const std::string& key);
  double number_or(const std::string& key, double fallback);
  int integer(const std::string& key);
  int integer_or(const std::string& key, int fallback);
  std::string string(const std::string& key);
  bool boolean(const std::string& key);
  std::string string_or(const std::string& key, const std::string& fallback);
  std::vector<double> numbers(const std::string& key);
  std::vector<double> numbers_or(const std::string& key, std::vector<double> fallback);
  std::vector<std::string> strings_or(const std::string& key, std::vector<std::string> fallback);
  // An enumerated key: its value must be one of `allowed` (the error lists them).
  std::string choice(const std::string& key, const std::vector<std::string>& allowed, const std::string& fallback);
  // An array of enumerated values, each one of `allowed`.
  std::vector<std::string> choices(const std::string& key, const std::vector<std::string>& allowed,
                                   std::vector<std::string> fallback);
  std::optional<TableReader> table(const std::string& key);
  // An array of tables ([[key]] …), each named "key[i]"; empty when the key is absent.
  std::vector<TableReader> tables(const std::string& key);
  // The table's keys in file order.
  [[nodiscard]] std::vector<std::string> keys() const;
  // Every key of the table as a number, in file order (for [parameters]).
  std::vector<std::pair<std::string, double>> all_numbers();

  // "spec.toml:12: [sweep] tau_min: <message>", for errors found after reading.
  [[nodiscard]] std::string where(const std::string& key) const;
  // Throws InputError for any key that was never read, suggesting the nearest known one.
  void reject_unknown_keys(const std::vector<std::string>& known_keys) const;

 private:
  const toml::value& get(const std::string& key);
  double as_number(const toml::value& v, const std::string& key) const;
  [[noreturn]] void fail(const toml::value& v, const std::string& key, const std::string& msg) const;

  const toml::value& table_;
  std::string name_;
  std::shared_ptr<const std::string> file_;
  std::set<std::string> read_;
};

// The whole spec file: its text (stored verbatim in results) and its root table.
class SpecFile {
 public:
  explicit SpecFile(const std::string& path);  // InputError on a missing file or bad syntax
  // A spec's text kept elsewhere (a results file's copy), read as if it were at `path`.
  SpecFile(const std::string& path, std::string text);
  [[nodiscard]] const std::string& text() const { return text_; }
  [[nodiscard]] const std::string& path() const { return *path_; }
  TableReader root();

  // Runs check() — an options struct's validate(), a problem's constructor — and
  // turns an InputError naming a field ("sweep.tau_min", "solver.starts",
  // "experiment[1].data.weights") into one naming the file, the line and the key:
  // "spec.toml:12: [sweep] tau_min: ...".
  template <class Check>
  void validate(Check&& check) const {
    try {
      check();
    } catch (const InputError& e) {
      throw located(e);
    }
  }
  [[nodiscard]] InputError located(const InputError& e) const;

 private:
  std::shared_ptr<const std::string> path_;
  std::string text_;
  toml::value root_;
};

// A strict number: the whole text must parse and be finite; InputError "what: '...' is not a number".
double parse_number(const std::string& text, const std::string& what);

}  // namespace attain::spec
