#pragma once
/// \file error.hpp
/// The error every reader and writer throws for bad input, and the one for outputs that would
/// overwrite an input: both map to exit code 2 at the command line.
#include <cstddef>
#include <stdexcept>
#include <string>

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

}  // namespace molar::io
