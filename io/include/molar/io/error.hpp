#pragma once
/// \file error.hpp
/// The error every reader and writer throws for bad input, and the one for outputs that would
/// overwrite an input: both map to exit code 2 at the command line.
#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace molar::io {

/// Bad input: the message is "FILE:LINE: reason" (LINE omitted when 0). Exit code 2 at the CLI.
class InputError : public std::runtime_error {
 public:
  InputError(std::string file, std::size_t line, const std::string& reason);
  const std::string& file() const noexcept { return file_; }
  std::size_t line() const noexcept { return line_; }

 private:
  std::string file_;
  std::size_t line_;
};

/// What a reader accepted but the caller should hear about. Readers take an optional pointer to
/// one (nullptr: the same reading, the warnings are not kept).
struct ReadReport {
  /// Decimals whose magnitude is below the smallest subnormal double (e.g. 1e-330): read as a
  /// zero of the same sign, as iostream and CGAL do, and counted here.
  std::size_t underflows = 0;
  std::string first_underflow;  ///< "FILE:LINE: 'TOKEN'" of the first one

  /// One line per kind of warning, for the command line to print; empty when there are none.
  std::vector<std::string> warnings() const;
};

}  // namespace molar::io
