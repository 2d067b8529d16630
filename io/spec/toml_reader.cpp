#include "io/spec/toml_reader.hpp"

#include <charconv>
#include <cmath>

#include <algorithm>
#include <cstdlib>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "engine/errors.hpp"
#include "engine/validate.hpp"

namespace attain::spec {

namespace {

std::size_t edit_distance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (a[i - 1] == b[j - 1] ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

std::string type_name(const toml::value& v) {
  std::ostringstream os;
  os << v.type();
  return os.str();
}

}  // namespace

TableReader::TableReader(const toml::value& table, std::string name, std::shared_ptr<const std::string> file)
    : table_(table), name_(std::move(name)), file_(std::move(file)) {}

std::string TableReader::where(const std::string& key) const {
  std::string s = *file_;
  if (table_.is_table() && table_.contains(key)) s += ":" + std::to_string(table_.at(key).location().line());
  return s + ": " + (name_.empty() ? "" : "[" + name_ + "] ") + key;
}

void TableReader::fail(const toml::value& v, const std::string& key, const std::string& msg) const {
  throw InputError(*file_ + ":" + std::to_string(v.location().line()) + ": " +
                   (name_.empty() ? "" : "[" + name_ + "] ") + key + ": " + msg);
}

bool TableReader::has(const std::string& key) const { return table_.contains(key); }

bool TableReader::is_table(const std::string& key) const { return table_.contains(key) && table_.at(key).is_table(); }

const toml::value& TableReader::get(const std::string& key) {
  if (!table_.contains(key)) {
    std::string hint;  // the key present in the file that is fewest typos away (and not read as another)
    int best = 3;
    for (const auto& [k, v] : table_.as_table()) {
      const int d = static_cast<int>(edit_distance(k, key)) + (read_.count(k) != 0 ? 1 : 0);
      if (d < best) {
        best = d;
        hint = " (found '" + k + "' at line " + std::to_string(v.location().line()) + ": misspelt?)";
      }
    }
    throw InputError(*file_ + ": " + (name_.empty() ? "the spec" : "[" + name_ + "]") + " is missing the key '" + key +
                     "'" + hint);
  }
  read_.insert(key);
  return table_.at(key);
}

double TableReader::as_number(const toml::value& v, const std::string& key) const {
  double d = 0.0;
  if (v.is_floating())
    d = v.as_floating();
  else if (v.is_integer())
    d = static_cast<double>(v.as_integer());
  else
    fail(v, key, "expected a number, found " + type_name(v));
  if (!std::isfinite(d)) fail(v, key, "'" + format_number(d) + "' is not a finite number");
  // toml11 reads a literal beyond a double's range (1e999) as ±DBL_MAX, silently.
  if (std::abs(d) == std::numeric_limits<double>::max())
    fail(v, key, "is beyond the range of a double (|x| < 1.8e308)");
  return d;
}

double TableReader::number(const std::string& key) { return as_number(get(key), key); }

double TableReader::number_or(const std::string& key, double fallback) { return has(key) ? number(key) : fallback; }

int TableReader::integer(const std::string& key) {
  const toml::value& v = get(key);
  if (!v.is_integer()) fail(v, key, "expected an integer, found " + type_name(v));
  const auto i = v.as_integer();
  if (i < -2147483647 || i > 2147483647) fail(v, key, "integer out of range");
  return static_cast<int>(i);
}

int TableReader::integer_or(const std::string& key, int fallback) { return has(key) ? integer(key) : fallback; }

std::string TableReader::string(const std::string& key) {
  const toml::value& v = get(key);
  if (!v.is_string()) fail(v, key, "expected a string, found " + type_name(v));
  return v.as_string().str;
}

bool TableReader::boolean(const std::string& key) {
  const toml::value& v = get(key);
  if (!v.is_boolean()) fail(v, key, "expected true or false, found " + type_name(v));
  return v.as_boolean();
}

std::string TableReader::string_or(const std::string& key, const std::string& fallback) {
  return has(key) ? string(key) : fallback;
}

std::vector<double> TableReader::numbers(const std::string& key) {
  const toml::value& v = get(key);
  if (!v.is_array()) fail(v, key, "expected an array of numbers, found " + type_name(v));
  std::vector<double> out;
  const auto& arr = v.as_array();
  for (std::size_t i = 0; i < arr.size(); ++i) out.push_back(as_number(arr[i], key + "[" + std::to_string(i) + "]"));
  return out;
}

std::vector<double> TableReader::numbers_or(const std::string& key, std::vector<double> fallback) {
  return has(key) ? numbers(key) : std::move(fallback);
}

std::vector<std::string> TableReader::strings_or(const std::string& key, std::vector<std::string> fallback) {
  if (!has(key)) return fallback;
  const toml::value& v = get(key);
  if (!v.is_array()) fail(v, key, "expected an array of strings, found " + type_name(v));
  std::vector<std::string> out;
  for (const auto& e : v.as_array()) {
    if (!e.is_string()) fail(e, key, "expected a string, found " + type_name(e));
    out.push_back(e.as_string().str);
  }
  return out;
}

std::string TableReader::choice(const std::string& key, const std::vector<std::string>& allowed,
                                const std::string& fallback) {
  if (!has(key)) return fallback;
  std::string value = string(key);
  try {
    require_choice(key, value, allowed);
  } catch (const InputError& e) {
    fail(table_.at(key), key, e.detail());
  }
  return value;
}

std::vector<std::string> TableReader::choices(const std::string& key, const std::vector<std::string>& allowed,
                                              std::vector<std::string> fallback) {
  if (!has(key)) return fallback;
  std::vector<std::string> values = strings_or(key, {});
  for (const auto& v : values) {
    try {
      require_choice(key, v, allowed);
    } catch (const InputError& e) {
      fail(table_.at(key), key, e.detail());
    }
  }
  return values;
}

std::optional<TableReader> TableReader::table(const std::string& key) {
  if (!has(key)) return std::nullopt;
  const toml::value& v = get(key);
  if (!v.is_table()) fail(v, key, "expected a table, found " + type_name(v));
  return TableReader(v, name_.empty() ? key : name_ + "." + key, file_);
}

std::vector<TableReader> TableReader::tables(const std::string& key) {
  std::vector<TableReader> out;
  if (!has(key)) return out;
  const toml::value& v = get(key);
  if (!v.is_array()) fail(v, key, "expected an array of tables ([[" + key + "]]), found " + type_name(v));
  const std::string prefix = name_.empty() ? key : name_ + "." + key;
  const auto& items = v.as_array();
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (!items[i].is_table()) fail(items[i], key, "expected an array of tables ([[" + key + "]]), found an array");
    out.emplace_back(items[i], prefix + "[" + std::to_string(i) + "]", file_);
  }
  return out;
}

std::vector<std::string> TableReader::keys() const {
  std::vector<std::pair<std::size_t, std::string>> keys;  // sorted by line: file order
  for (const auto& [k, v] : table_.as_table()) keys.emplace_back(v.location().line(), k);
  std::sort(keys.begin(), keys.end());
  std::vector<std::string> out;
  for (auto& [line, k] : keys) out.push_back(std::move(k));
  return out;
}

std::vector<std::pair<std::string, double>> TableReader::all_numbers() {
  std::vector<std::pair<std::string, double>> out;
  for (const std::string& k : keys()) out.emplace_back(k, number(k));
  return out;
}

void TableReader::reject_unknown_keys(const std::vector<std::string>& known_keys) const {
  std::vector<std::string> known = known_keys;
  for (const auto& k : read_)
    if (std::find(known.begin(), known.end(), k) == known.end()) known.push_back(k);
  for (const auto& [k, v] : table_.as_table()) {
    if (read_.count(k) || std::find(known.begin(), known.end(), k) != known.end()) continue;
    std::string suggestion;
    std::size_t best = 3;  // suggest only near misses
    for (const auto& cand : known) {
      const std::size_t d = edit_distance(k, cand);
      if (d < best) {
        best = d;
        suggestion = cand;
      }
    }
    std::string list;
    for (const auto& cand : known) list += (list.empty() ? "" : ", ") + cand;
    fail(v, k,
         "unknown key" + (suggestion.empty() ? "" : " (did you mean '" + suggestion + "'?)") +
             "; known keys here: " + list);
  }
}

namespace {

std::string read_whole_file(const std::string& path) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError("spec file '" + path + "' is a folder, not a spec (a .toml file)");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("cannot read spec file '" + path + "'");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// TOML is UTF-8. toml11 3.7 reads past the end of its buffer on a malformed
// sequence inside a literal string (found by tests/fuzz/fuzz_spec: a heap overflow
// under ASan, garbage or a crash without), so the bytes are checked first.
void check_utf8(const std::string& text, const std::string& path) {
  int line = 1;
  std::size_t line_start = 0;
  for (std::size_t i = 0; i < text.size();) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      line_start = ++i;
      continue;
    }
    // Length and smallest value of the sequence a lead byte starts (RFC 3629).
    std::size_t length = 1;
    std::uint32_t code = c, smallest = 0;
    if (c >= 0xC2 && c <= 0xDF)
      length = 2, code = c & 0x1F, smallest = 0x80;
    else if (c >= 0xE0 && c <= 0xEF)
      length = 3, code = c & 0x0F, smallest = 0x800;
    else if (c >= 0xF0 && c <= 0xF4)
      length = 4, code = c & 0x07, smallest = 0x10000;
    else if (c >= 0x80)
      length = 0;  // a continuation byte, or a lead byte UTF-8 never uses
    bool valid = length > 0 && i + length <= text.size();
    for (std::size_t k = 1; valid && k < length; ++k) {
      const auto next = static_cast<unsigned char>(text[i + k]);
      valid = (next & 0xC0) == 0x80;
      code = (code << 6) | (next & 0x3F);
    }
    valid = valid && code >= smallest && code <= 0x10FFFF && (code < 0xD800 || code > 0xDFFF);
    if (!valid) {
      char byte[8];
      std::snprintf(byte, sizeof byte, "0x%02x", c);
      throw InputError(path + ":" + std::to_string(line) + ": byte " + byte + " at column " +
                       std::to_string(i - line_start + 1) + " is not UTF-8 (a TOML file is UTF-8 text)");
    }
    i += length;
  }
}

}  // namespace

SpecFile::SpecFile(const std::string& path) : SpecFile(path, read_whole_file(path)) {}

namespace {

// toml11 parses arrays and inline tables recursively: thousands of '[' or '{'
// deep overflow its stack. No spec needs more than a few levels; refuse before
// parsing, at the line where the nesting passes the limit. Strings and comments
// are skipped (a bracket inside them is text); table headers close on their line.
constexpr int kMaxNesting = 64;

void check_nesting(const std::string& text, const std::string& path) {
  int depth = 0, line = 1;
  for (std::size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (c == '\n') ++line;
    if (c == '#') {
      while (i + 1 < text.size() && text[i + 1] != '\n') ++i;
    } else if (c == '"' || c == '\'') {
      const bool triple = text.compare(i, 3, std::string(3, c)) == 0;
      const std::string close = triple ? std::string(3, c) : std::string(1, c);
      for (i += close.size(); i < text.size(); ++i) {
        if (text[i] == '\n') ++line;
        if (c == '"' && text[i] == '\\') {
          ++i;
          continue;
        }
        if (text.compare(i, close.size(), close) == 0) {
          i += close.size() - 1;
          break;
        }
      }
    } else if (c == '[' || c == '{') {
      if (++depth > kMaxNesting)
        throw InputError(path + ":" + std::to_string(line) + ": arrays or inline tables nested more than " +
                         std::to_string(kMaxNesting) + " deep");
    } else if (c == ']' || c == '}') {
      depth = std::max(0, depth - 1);
    }
  }
}

}  // namespace

namespace {

// toml11's message quotes the offending line, then a caret line as long: a megabyte line
// became two megabytes of message. Each line of it is cut to what a terminal shows.
std::string shortened_lines(const std::string& message) {
  constexpr std::size_t kShown = 160;
  std::string out;
  std::size_t start = 0;
  while (start <= message.size()) {
    std::size_t end = message.find('\n', start);
    if (end == std::string::npos) end = message.size();
    const std::size_t length = end - start;
    std::size_t shown = std::min(length, kShown);
    // Not inside a UTF-8 sequence: back to its first byte.
    while (shown < length && shown > 0 && (static_cast<unsigned char>(message[start + shown]) & 0xC0) == 0x80) --shown;
    out += message.substr(start, shown);
    if (length > kShown) out += " … (" + std::to_string(length) + " characters)";
    if (end == message.size()) break;
    out += '\n';
    start = end + 1;
  }
  return out;
}

}  // namespace

SpecFile::SpecFile(const std::string& path, std::string text)
    : path_(std::make_shared<const std::string>(path)), text_(std::move(text)) {
  check_utf8(text_, path);
  check_nesting(text_, path);
  try {
    std::istringstream is(text_);
    root_ = toml::parse(is, path);
  } catch (const toml::syntax_error& e) {
    throw InputError("spec file '" + path + "' is not valid TOML:\n" + shortened_lines(e.what()));
  }
}

TableReader SpecFile::root() { return TableReader(root_, "", path_); }

InputError SpecFile::located(const InputError& e) const {
  const std::string& field = e.field();
  if (field.empty()) return InputError(*path_ + ": " + e.what());
  // "key", "table.key" or "table.sub.key", with an optional "[i]" at the end (an
  // element of the key's value) or after a table's name (an element of an array of
  // tables: "experiment[1].x0"); the line is the key's.
  std::vector<std::string> parts;
  std::vector<long> index;  // per part: the array element it names, or -1
  std::string suffix;
  for (std::size_t begin = 0;;) {
    const std::size_t dot = field.find('.', begin);
    std::string part = field.substr(begin, dot == std::string::npos ? std::string::npos : dot - begin);
    long element = -1;
    const std::size_t bracket = part.find('[');
    if (bracket != std::string::npos) {
      if (dot == std::string::npos) {
        suffix = part.substr(bracket);
      } else {
        element = std::strtol(part.c_str() + bracket + 1, nullptr, 10);
      }
      part.resize(bracket);
    }
    parts.push_back(part);
    index.push_back(element);
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  const toml::value* v = &root_;
  for (std::size_t i = 0; i < parts.size(); ++i) {
    v = v != nullptr && v->is_table() && v->contains(parts[i]) ? &v->at(parts[i]) : nullptr;
    if (v != nullptr && index[i] >= 0)
      v = v->is_array() && static_cast<std::size_t>(index[i]) < v->as_array().size() ? &v->as_array()[index[i]]
                                                                                     : nullptr;
  }
  std::string where = *path_;
  if (v != nullptr) where += ":" + std::to_string(v->location().line());
  std::string table;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i)
    table += (i ? "." : "") + parts[i] + (index[i] >= 0 ? "[" + std::to_string(index[i]) + "]" : "");
  return InputError(where + ": " + (table.empty() ? "" : "[" + table + "] ") + parts.back() + suffix + ": " +
                    e.detail());
}

double parse_number(const std::string& text, const std::string& what) {
  double v = 0.0;
  const char* b = text.data();
  const char* e = b + text.size();
  while (b < e && *b == ' ') ++b;
  while (e > b && (e[-1] == ' ' || e[-1] == '\r')) --e;
  const auto res = std::from_chars(b, e, v);
  if (res.ec != std::errc() || res.ptr != e) throw InputError(what + ": '" + text + "' is not a number");
  if (!std::isfinite(v)) throw InputError(what + ": '" + text + "' is not a finite number");
  return v;
}

}  // namespace attain::spec
