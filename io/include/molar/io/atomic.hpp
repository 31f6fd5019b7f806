#pragma once
/// \file atomic.hpp
/// Writing so that a failed run leaves no partial file (DESIGN.md, "Nothing lost"): every output is
/// written to a temporary name beside it and renamed into place.
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <utility>
#include <vector>

#include "molar/io/error.hpp"

namespace molar::io {

/// Runs `body` on a stream to `file`.tmp.<pid>, then renames it onto `file`; on an exception the
/// temporary is removed and the exception rethrown.
void write_atomically(const std::filesystem::path& file, const std::function<void(std::ostream&)>& body);

/// Like write_atomically for several files that belong together (.node + .ele): all are written to
/// temporaries first and renamed only when every body succeeded; on failure none is left behind.
void write_files_atomically(
    const std::vector<std::pair<std::filesystem::path, std::function<void(std::ostream&)>>>& files);

}  // namespace molar::io
