#pragma once
/// \file scan.hpp
/// Internal to the readers and writers (not installed): a bounds-checked tokenizer over a whole-file
/// buffer that tracks line numbers, number parsing with std::from_chars, and a chunked output buffer.
/// Every reader is a function over a std::string_view, so it can be fuzzed without files; nothing
/// here indexes past the end of the view.
#include <locale.h>

#include <cerrno>
#include <charconv>
#include <clocale>
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <limits>
#include <ostream>
#include <string>
#include <string_view>
#include <system_error>
#include <type_traits>
#include <vector>

#include "molar/io/charconv.hpp"
#include "molar/io/error.hpp"
#include "molar/triangulation/mesh_data.hpp"

namespace molar::io {
// The plain data types of triangulation/mesh_data.hpp, by their short names inside io.
using triangulation::Index;
using triangulation::MeshData;
using triangulation::no_index;
using triangulation::PointSet;
using triangulation::Tet;
}  // namespace molar::io

namespace molar::io::detail {

/// Blank characters inside a line ('\n' ends a line and is handled separately).
inline bool is_blank(char c) noexcept { return c == ' ' || c == '\t' || c == '\r' || c == '\v' || c == '\f'; }

/// Why a decimal did not fit a double: its magnitude is above DBL_MAX or below the smallest
/// subnormal. Decided from the decimal exponent of the leading significant digit, which is >= 308
/// or <= -325 whenever std::from_chars reports out of range.
inline bool decimal_underflows(std::string_view s) noexcept {
  std::size_t i = 0;
  if (i < s.size() && (s[i] == '+' || s[i] == '-')) ++i;
  std::int64_t lead = 0;  // decimal exponent of the first nonzero digit, before the 'e' part
  bool seen_digit = false, after_point = false;
  std::int64_t integer_digits = 0, zeros_after_point = 0;
  for (; i < s.size() && s[i] != 'e' && s[i] != 'E'; ++i) {
    if (s[i] == '.') {
      after_point = true;
    } else if (!seen_digit && s[i] == '0') {
      if (after_point) ++zeros_after_point;
    } else {
      if (!seen_digit) seen_digit = true;
      if (!after_point) ++integer_digits;
    }
  }
  if (!seen_digit) return true;
  lead = integer_digits > 0 ? integer_digits - 1 : -(zeros_after_point + 1);
  std::int64_t exponent = 0;
  if (i < s.size()) {
    ++i;
    bool negative = false;
    if (i < s.size() && (s[i] == '+' || s[i] == '-')) negative = s[i++] == '-';
    for (; i < s.size() && exponent < (std::int64_t{1} << 40); ++i) exponent = 10 * exponent + (s[i] - '0');
    if (negative) exponent = -exponent;
  }
  return lead + exponent < 0;
}

using io::double_from_chars;

enum class ParsedReal { ok, bad, underflow, overflow };

/// Parses the whole of `s` as a double (a leading '+' allowed); "nan"/"inf" parse (the caller
/// decides whether they are allowed). A decimal below the smallest subnormal gives a zero of its
/// sign and `underflow`; one above DBL_MAX gives `overflow`.
inline ParsedReal parse_real(std::string_view s, double& out) noexcept {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && s.front() == '-') return ParsedReal::bad;
  }
  if (s.empty()) return ParsedReal::bad;
  const char* end = s.data() + s.size();
  auto [p, ec] = double_from_chars(s.data(), end, out);
  if (p != end) return ParsedReal::bad;
  if (ec == std::errc::result_out_of_range) {
    if (!decimal_underflows(s)) return ParsedReal::overflow;
    out = s.front() == '-' ? -0.0 : 0.0;
    return ParsedReal::underflow;
  }
  return ec == std::errc() ? ParsedReal::ok : ParsedReal::bad;
}

/// Parses the whole of `s` as a double; false on anything parse_real does not call ok.
inline bool parse_double(std::string_view s, double& out) noexcept {
  return parse_real(s, out) == ParsedReal::ok;
}

/// A UTF-8 byte order mark at the start of a text file (some Windows tools write one) is not data.
inline std::string_view strip_bom(std::string_view bytes) noexcept {
  if (bytes.size() >= 3 && bytes.substr(0, 3) == "\xEF\xBB\xBF") bytes.remove_prefix(3);
  return bytes;
}

/// Parses the whole of `s` as a signed 64-bit integer (a leading '+' allowed).
inline bool parse_int(std::string_view s, std::int64_t& out) noexcept {
  if (!s.empty() && s.front() == '+') {
    s.remove_prefix(1);
    if (!s.empty() && s.front() == '-') return false;
  }
  if (s.empty()) return false;
  const char* end = s.data() + s.size();
  auto [p, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && p == end;
}

/// Quotes a token for an error message, cut short so a binary blob does not flood the terminal.
inline std::string quoted(std::string_view token) {
  std::string out = "'";
  for (char c : token.substr(0, 40)) out += (static_cast<unsigned char>(c) < 32 || c == 127) ? '?' : c;
  if (token.size() > 40) out += "...";
  return out + "'";
}

/// A tokenizer over a buffer. `token()` crosses line ends and skips comments; `token_in_line()`
/// stops at the end of the current line (returns an empty view there), which the line-oriented
/// formats (.xyz, .node, .off) use to ignore extra columns and detect short lines.
class Scanner {
 public:
  /// `report` (may be null) counts decimals read as 0 because they underflow.
  Scanner(std::string_view file, std::string_view text, bool hash_comments, std::size_t first_line = 1,
          ReadReport* report = nullptr)
      : file_(file),
        text_(text),
        hash_comments_(hash_comments),
        line_(first_line),
        first_line_(first_line),
        token_line_(first_line),
        report_(report) {}

  std::string_view token() {
    skip_blank(true);
    return take();
  }
  std::string_view token_in_line() {
    skip_blank(false);
    return take();
  }
  /// Skips the rest of the current line including its '\n'.
  void next_line() {
    std::size_t nl = text_.find('\n', pos_);
    if (nl == std::string_view::npos) {
      pos_ = text_.size();
    } else {
      pos_ = nl + 1;
      ++line_;
    }
  }
  /// True when only blanks and comments remain.
  bool at_end() {
    skip_blank(true);
    return pos_ >= text_.size();
  }
  /// True when only blanks and a comment remain on the current line.
  bool at_line_end() {
    skip_blank(false);
    return pos_ >= text_.size() || text_[pos_] == '\n';
  }

  std::size_t position() const noexcept { return pos_; }
  std::size_t line() const noexcept { return token_line_; }
  std::size_t current_line() const noexcept { return line_; }
  std::string_view file() const noexcept { return file_; }
  std::string_view text() const noexcept { return text_; }

  [[noreturn]] void fail(const std::string& reason) const {
    throw InputError(std::string(file_), token_line_, reason);
  }
  [[noreturn]] void fail_at(std::size_t line, const std::string& reason) const {
    throw InputError(std::string(file_), line, reason);
  }

  /// A token that must be present. `what` names it in the error ("x coordinate of vertex 3"): a
  /// string, or a callable returning one, so that hot loops build the text only on failure.
  template <class What>
  std::string_view require(bool in_line, const What& what) {
    std::string_view t = in_line ? token_in_line() : token();
    if (t.empty()) {
      if (pos_ >= text_.size()) fail("unexpected end of file: expected " + describe(what));
      fail("line ends early: expected " + describe(what));
    }
    return t;
  }
  template <class What>
  double real(bool in_line, const What& what) {
    std::string_view t = require(in_line, what);
    double v = 0;
    switch (parse_real(t, v)) {
      case ParsedReal::ok:
        break;
      case ParsedReal::underflow:
        if (report_ && report_->underflows++ == 0)
          report_->first_underflow =
              std::string(file_) + ":" + std::to_string(token_line_) + ": " + quoted(t);
        break;
      case ParsedReal::overflow:
        fail("cannot parse " + quoted(t) + ": beyond the largest double, 1.7976931348623157e308 (" +
             describe(what) + ")");
      case ParsedReal::bad:
        fail("cannot parse " + quoted(t) + " as a number (" + describe(what) + ")");
    }
    return v;
  }
  /// A finite coordinate: NaN and infinities are rejected (DESIGN.md, "bad input").
  template <class What>
  double coordinate(bool in_line, const What& what) {
    double v = real(in_line, what);
    if (!std::isfinite(v)) fail("non-finite coordinate (" + describe(what) + ")");
    return v;
  }
  template <class What>
  std::int64_t integer(bool in_line, const What& what) {
    std::string_view t = require(in_line, what);
    std::int64_t v = 0;
    if (!parse_int(t, v)) fail("cannot parse " + quoted(t) + " as an integer (" + describe(what) + ")");
    return v;
  }
  /// A non-negative count, at most `limit`.
  template <class What>
  std::uint64_t count(bool in_line, const What& what,
                      std::uint64_t limit = std::numeric_limits<Index>::max() - 1) {
    std::int64_t v = integer(in_line, what);
    if (v < 0) fail("negative " + describe(what) + " " + std::to_string(v));
    if (static_cast<std::uint64_t>(v) > limit)
      fail(describe(what) + " " + std::to_string(v) + " is too large");
    return static_cast<std::uint64_t>(v);
  }
  /// Requires the next token to equal `word`.
  void expect(std::string_view word) {
    std::string_view t = token();
    if (t != word) {
      if (t.empty()) fail("unexpected end of file: expected " + std::string(word));
      fail("expected " + std::string(word) + ", found " + quoted(t));
    }
  }

 private:
  template <class What>
  static std::string describe(const What& what) {
    if constexpr (std::is_invocable_v<const What&>) {
      return std::string(what());
    } else {
      return std::string(what);
    }
  }
  void skip_blank(bool cross_lines) {
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == '\n') {
        if (!cross_lines) return;
        ++line_;
        ++pos_;
      } else if (is_blank(c)) {
        ++pos_;
      } else if (c == '#' && hash_comments_) {
        std::size_t nl = text_.find('\n', pos_);
        pos_ = nl == std::string_view::npos ? text_.size() : nl;
      } else {
        return;
      }
    }
  }
  std::string_view take() {
    token_line_ = line_;
    // At the end of a file that ends with '\n' name the last line, not the empty one after it.
    if (pos_ >= text_.size() && line_ > first_line_ && !text_.empty() && text_.back() == '\n')
      token_line_ = line_ - 1;
    std::size_t start = pos_;
    while (pos_ < text_.size()) {
      char c = text_[pos_];
      if (c == '\n' || is_blank(c) || (c == '#' && hash_comments_)) break;
      ++pos_;
    }
    return text_.substr(start, pos_ - start);
  }

  std::string_view file_;
  std::string_view text_;
  bool hash_comments_;
  std::size_t pos_ = 0;
  std::size_t line_;
  std::size_t first_line_;
  std::size_t token_line_;
  ReadReport* report_;
};

/// Capacity to reserve for `declared` items when each takes at least `min_bytes` of the buffer:
/// a lying header must not make us allocate more than the file could hold.
inline std::size_t safe_reserve(std::uint64_t declared, std::size_t buffer_bytes, std::size_t min_bytes) {
  std::uint64_t cap = buffer_bytes / (min_bytes == 0 ? 1 : min_bytes) + 1;
  return static_cast<std::size_t>(declared < cap ? declared : cap);
}

/// Output in large chunks: formatting with std::to_chars into a string, written every ~1 MiB, keeps
/// writing millions of numbers in seconds.
class OutBuffer {
 public:
  explicit OutBuffer(std::ostream& out) : out_(out) { buf_.reserve(chunk + 256); }
  ~OutBuffer() = default;
  OutBuffer(const OutBuffer&) = delete;
  OutBuffer& operator=(const OutBuffer&) = delete;

  OutBuffer& text(std::string_view s) {
    buf_.append(s);
    maybe_flush();
    return *this;
  }
  OutBuffer& ch(char c) {
    buf_.push_back(c);
    return *this;
  }
  /// Shortest representation that round-trips exactly.
  OutBuffer& real(double v) {
    char tmp[64];
    auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, r.ptr);
    maybe_flush();
    return *this;
  }
  /// 17 significant digits (%.17g), which also round-trips; used where a fixed digit count is wanted.
  OutBuffer& real17(double v) {
    char tmp[64];
    auto r = std::to_chars(tmp, tmp + sizeof tmp, v, std::chars_format::general, 17);
    buf_.append(tmp, r.ptr);
    maybe_flush();
    return *this;
  }
  OutBuffer& integer(std::int64_t v) {
    char tmp[32];
    auto r = std::to_chars(tmp, tmp + sizeof tmp, v);
    buf_.append(tmp, r.ptr);
    maybe_flush();
    return *this;
  }
  void flush() {
    out_.write(buf_.data(), static_cast<std::streamsize>(buf_.size()));
    buf_.clear();
  }

 private:
  static constexpr std::size_t chunk = 1u << 20;
  void maybe_flush() {
    if (buf_.size() >= chunk) flush();
  }
  std::ostream& out_;
  std::string buf_;
};

/// A TetGen .node file: its points and the index of its first point (0 or 1), which .ele uses too.
struct NodeFile {
  PointSet points;
  std::int64_t base = 0;
};
NodeFile read_node_buffer(std::string_view name, std::string_view bytes, ReadReport* report = nullptr);

/// The `.vtu` reader (read_vtu.cpp).
MeshData read_vtu(std::string_view name, std::string_view bytes, ReadReport* report);

/// Lower-case extension including the dot (".ply"), or the format name given with or without a dot.
std::string normalized_format(std::string_view format_or_extension);

/// Reads a whole file into memory; InputError (line 0) when it cannot be opened or read.
std::string read_file_bytes(const std::filesystem::path& file);

/// Writes sorted tetrahedra as `.tets` lines (tets.cpp).
void write_tets_text(OutBuffer& out, const std::vector<Tet>& sorted);

}  // namespace molar::io::detail
