// Internal: a small, fast, bounds-checked tokenizer for the text formats.
#pragma once

#include <charconv>
#include <cstdint>
#include <string>
#include <string_view>

namespace meshprep::io {

/// Iterates over lines; within a line, over whitespace-separated tokens.
class TextScanner {
 public:
  explicit TextScanner(std::string_view data) : data_(data) {}

  /// Moves to the next line; false at the end. `line_number()` is 1-based.
  bool next_line() {
    if (pos_ >= data_.size()) return false;
    std::size_t end = data_.find('\n', pos_);
    if (end == std::string_view::npos) end = data_.size();
    line_ = data_.substr(pos_, end - pos_);
    if (!line_.empty() && line_.back() == '\r') line_.remove_suffix(1);
    pos_ = end + 1;
    ++line_no_;
    cur_ = 0;
    return true;
  }
  std::size_t line_number() const { return line_no_; }
  std::string_view line() const { return line_; }
  /// The remainder of the current line after the tokens read so far, trimmed.
  std::string_view rest() {
    skip_space();
    std::string_view r = line_.substr(cur_);
    while (!r.empty() && (r.back() == ' ' || r.back() == '\t')) r.remove_suffix(1);
    return r;
  }

  /// Next token on the current line (empty when none is left).
  std::string_view token() {
    skip_space();
    std::size_t b = cur_;
    while (cur_ < line_.size() && !is_space(line_[cur_])) ++cur_;
    return line_.substr(b, cur_ - b);
  }
  bool at_line_end() {
    skip_space();
    return cur_ >= line_.size();
  }

  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\v' || c == '\f'; }

 private:
  void skip_space() {
    while (cur_ < line_.size() && is_space(line_[cur_])) ++cur_;
  }
  std::string_view data_;
  std::size_t pos_ = 0;
  std::string_view line_;
  std::size_t cur_ = 0;
  std::size_t line_no_ = 0;
};

/// Parses the whole token as a number; false if it is not one.
inline bool parse_double(std::string_view t, double& v) {
  if (t.empty()) return false;
  if (t.front() == '+') t.remove_prefix(1);
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}
inline bool parse_int64(std::string_view t, std::int64_t& v) {
  if (t.empty()) return false;
  if (t.front() == '+') t.remove_prefix(1);
  auto r = std::from_chars(t.data(), t.data() + t.size(), v);
  return r.ec == std::errc() && r.ptr == t.data() + t.size();
}

}  // namespace meshprep::io
