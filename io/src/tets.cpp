/// \file tets.cpp
/// The canonical `.tets` form (DESIGN.md), its writer body and its reader.
#include "molar/io/tets.hpp"

#include <algorithm>
#include <sstream>

#include "scan.hpp"

namespace molar::io {

// ---- canonical tetrahedra --------------------------------------------------------------------

std::vector<Tet> canonical_tets(std::vector<Tet> tets) {
  for (Tet& t : tets) std::sort(t.begin(), t.end());
  std::sort(tets.begin(), tets.end());
  return tets;
}

namespace detail {

void write_tets_text(OutBuffer& out, const std::vector<Tet>& sorted) {
  for (const Tet& t : sorted) {
    out.integer(t[0]).ch(' ').integer(t[1]).ch(' ').integer(t[2]).ch(' ').integer(t[3]).ch('\n');
  }
}

}  // namespace detail

std::string canonical_tets_text(const std::vector<Tet>& tets) {
  std::ostringstream s;
  {
    detail::OutBuffer out(s);
    detail::write_tets_text(out, canonical_tets(tets));
    out.flush();
  }
  return std::move(s).str();
}

// ---- .tets reader ----------------------------------------------------------------------------

std::vector<Tet> read_tets_from_buffer(std::string_view name, std::string_view bytes,
                                       std::size_t vertex_count) {
  bytes = detail::strip_bom(bytes);
  if (bytes.empty()) throw InputError(std::string(name), 1, "empty file");
  detail::Scanner s(name, bytes, false);
  std::vector<Tet> tets;
  tets.reserve(detail::safe_reserve(bytes.size() / 16, bytes.size(), 8));
  while (!s.at_end()) {
    Tet t{};
    for (int k = 0; k < 4; ++k) {
      std::int64_t v = s.integer(k != 0, [&] {
        return "index " + std::to_string(k + 1) + " of tetrahedron " + std::to_string(tets.size());
      });
      if (v < 0 || v >= static_cast<std::int64_t>(no_index))
        s.fail("vertex index " + std::to_string(v) + " out of range");
      if (vertex_count != 0 && static_cast<std::uint64_t>(v) >= vertex_count)
        s.fail("vertex index " + std::to_string(v) + " out of range (" + std::to_string(vertex_count) +
               " points)");
      t[static_cast<std::size_t>(k)] = static_cast<Index>(v);
    }
    if (!s.at_line_end()) s.fail("more than 4 indices on a line");
    tets.push_back(t);
    s.next_line();
  }
  return tets;
}

std::vector<Tet> read_tets(const std::filesystem::path& file, std::size_t vertex_count) {
  std::string bytes = detail::read_file_bytes(file);
  return read_tets_from_buffer(file.string(), bytes, vertex_count);
}

}  // namespace molar::io
