/// \file atomic.cpp
/// Atomic writes: temporaries beside the targets, renamed when every body succeeded.
#include "molar/io/atomic.hpp"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <string>
#include <system_error>

namespace molar::io {

// ---- atomic writes ---------------------------------------------------------------------------

void write_files_atomically(
    const std::vector<std::pair<std::filesystem::path, std::function<void(std::ostream&)>>>& files) {
  std::vector<std::filesystem::path> temps;
  std::size_t renamed = 0;
  auto clean_up = [&] {
    std::error_code ignored;
    for (std::size_t i = 0; i < temps.size(); ++i) std::filesystem::remove(temps[i], ignored);
    // A companion already moved into place belongs to a write that failed as a whole.
    for (std::size_t i = 0; i < renamed; ++i) std::filesystem::remove(files[i].first, ignored);
  };
  try {
    for (const auto& [file, body] : files) {
      std::filesystem::path temp = file;
      temp += ".tmp." + std::to_string(::getpid());
      temps.push_back(temp);
      std::ofstream out(temp, std::ios::binary | std::ios::trunc);
      if (!out)
        throw InputError(file.string(), 0, std::string("cannot open for writing: ") + std::strerror(errno));
      body(out);
      out.flush();
      if (!out) throw InputError(file.string(), 0, "write failed (disk full?)");
      out.close();
      if (out.fail()) throw InputError(file.string(), 0, "write failed on close");
    }
    for (std::size_t i = 0; i < files.size(); ++i) {
      std::error_code ec;
      std::filesystem::rename(temps[i], files[i].first, ec);
      if (ec) throw InputError(files[i].first.string(), 0, "cannot rename temporary file: " + ec.message());
      ++renamed;
    }
  } catch (...) {
    clean_up();
    throw;
  }
}

void write_atomically(const std::filesystem::path& file, const std::function<void(std::ostream&)>& body) {
  write_files_atomically({{file, body}});
}

}  // namespace molar::io
