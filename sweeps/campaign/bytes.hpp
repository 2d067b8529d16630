// A plain byte encoding for what crosses a process boundary (MPI messages): a
// writer appends ints, doubles, strings and vectors; a reader takes them back in
// the same order and refuses a message that ends early. Same machine type
// everywhere (one cluster), so numbers are copied as they are: bit for bit.
#pragma once

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "engine/errors.hpp"

namespace attain::campaign {

class ByteWriter {
 public:
  void i64(std::int64_t v) { raw(&v, sizeof v); }
  void f64(double v) { raw(&v, sizeof v); }
  void str(const std::string& s) {
    i64(static_cast<std::int64_t>(s.size()));
    raw(s.data(), s.size());
  }
  void f64s(const std::vector<double>& v) {
    i64(static_cast<std::int64_t>(v.size()));
    raw(v.data(), v.size() * sizeof(double));
  }
  [[nodiscard]] const std::string& bytes() const { return out_; }
  std::string take() { return std::move(out_); }

 private:
  void raw(const void* p, std::size_t n) { out_.append(static_cast<const char*>(p), n); }
  std::string out_;
};

class ByteReader {
 public:
  explicit ByteReader(const std::string& in) : in_(in) {}
  std::int64_t i64() {
    std::int64_t v = 0;
    raw(&v, sizeof v);
    return v;
  }
  double f64() {
    double v = 0.0;
    raw(&v, sizeof v);
    return v;
  }
  std::string str() {
    const std::size_t n = size();
    std::string s(n, '\0');
    raw(s.data(), n);
    return s;
  }
  std::vector<double> f64s() {
    const std::size_t n = size();
    std::vector<double> v(n);
    raw(v.data(), n * sizeof(double));
    return v;
  }
  [[nodiscard]] bool done() const { return pos_ == in_.size(); }

 private:
  std::size_t size() {
    const std::int64_t n = i64();
    if (n < 0 || static_cast<std::size_t>(n) > in_.size() - pos_)
      ATTAIN_ASSERT(false, "a message's length field is corrupt");
    return static_cast<std::size_t>(n);
  }
  void raw(void* p, std::size_t n) {
    ATTAIN_ASSERT(n <= in_.size() - pos_, "a message ended early");
    std::memcpy(p, in_.data() + pos_, n);
    pos_ += n;
  }
  const std::string& in_;
  std::size_t pos_ = 0;
};

}  // namespace attain::campaign
