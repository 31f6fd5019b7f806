/// \file error.cpp
/// InputError and the file helpers every reader shares (whole-file reads, format names).
#include "molar/io/error.hpp"

#include <cctype>
#include <cerrno>
#include <cstring>
#include <fstream>
#include <system_error>

#include "scan.hpp"

namespace molar::io {

namespace {
std::string input_error_message(const std::string& file, std::size_t line, const std::string& reason) {
  return line == 0 ? file + ": " + reason : file + ":" + std::to_string(line) + ": " + reason;
}
}  // namespace

InputError::InputError(std::string file, std::size_t line, const std::string& reason)
    : std::runtime_error(input_error_message(file, line, reason)), file_(std::move(file)), line_(line) {}

std::vector<std::string> ReadReport::warnings() const {
  std::vector<std::string> out;
  if (underflows > 0)
    out.push_back(std::to_string(underflows) + " number" + (underflows == 1 ? "" : "s") +
                  " below the smallest subnormal double read as 0 (first: " + first_underflow + ")");
  return out;
}

namespace detail {

std::string normalized_format(std::string_view format_or_extension) {
  std::string f(format_or_extension);
  for (char& c : f) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (f.empty() || f.front() != '.') f.insert(f.begin(), '.');
  return f;
}

std::string read_file_bytes(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string(), 0, std::string("cannot open: ") + std::strerror(errno));
  std::error_code ec;
  auto size = std::filesystem::file_size(file, ec);
  std::string bytes;
  if (!ec) bytes.reserve(static_cast<std::size_t>(size));
  char chunk[1 << 16];
  while (in.read(chunk, sizeof chunk) || in.gcount() > 0)
    bytes.append(chunk, static_cast<std::size_t>(in.gcount()));
  if (in.bad()) throw InputError(file.string(), 0, "read error");
  return bytes;
}

}  // namespace detail

}  // namespace molar::io
