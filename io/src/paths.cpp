/// \file paths.cpp
/// File identity for require_distinct_files.
#include "molar/io/paths.hpp"

#include <optional>
#include <system_error>

#include "scan.hpp"

namespace molar::io {
namespace fs = std::filesystem;

std::vector<fs::path> companion_files(const fs::path& file) {
  std::vector<fs::path> out{file};
  const std::string e = detail::normalized_format(file.extension().string());
  if (e == ".node" || e == ".ele") {
    fs::path other = file;
    other.replace_extension(e == ".node" ? ".ele" : ".node");
    out.push_back(std::move(other));
  }
  return out;
}

namespace {

/// One file as it will be compared: the path as given (for messages) and, when the file does not
/// exist, the key its identity is judged by.
struct Named {
  fs::path given;  ///< what the user wrote (or the companion derived from it)
  fs::path shown;  ///< the option's own path, named in the message
  bool exists = false;
  fs::path key;  ///< weakly canonical, for files that do not exist yet
};

/// Follows a chain of dangling symbolic links to the path a write would create (a write through a
/// dangling link creates its target); bounded like the kernel's ELOOP limit.
fs::path resolve_dangling(fs::path p) {
  std::error_code ec;
  for (int hop = 0; hop < 40; ++hop) {
    if (!fs::is_symlink(fs::symlink_status(p, ec))) break;
    fs::path target = fs::read_symlink(p, ec);
    if (ec) break;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  return p;
}

Named named(const fs::path& given, const fs::path& shown) {
  Named n;
  n.given = given;
  n.shown = shown;
  std::error_code ec;
  n.exists = fs::exists(given, ec);
  if (!n.exists) {
    n.key = fs::weakly_canonical(fs::absolute(resolve_dangling(given), ec), ec);
    if (ec) n.key = fs::absolute(given).lexically_normal();
  }
  return n;
}

bool same_file(const Named& a, const Named& b) {
  if (a.exists != b.exists) return false;
  if (!a.exists) return a.key == b.key;
  std::error_code ec;
  return fs::equivalent(a.given, b.given, ec) && !ec;
}

std::string describe(const Named& n) {
  if (n.given == n.shown) return "'" + n.shown.string() + "'";
  return "'" + n.shown.string() + "' (its companion '" + n.given.string() + "')";
}

}  // namespace

void require_distinct_files(std::span<const fs::path> inputs, std::span<const fs::path> outputs) {
  std::vector<Named> ins;
  // Inputs need no companions: an output that is a companion of an input (.ele beside the .node
  // read) has that input among its own companions.
  for (const fs::path& in : inputs)
    if (!in.empty()) ins.push_back(named(in, in));
  std::vector<Named> outs;
  for (const fs::path& out : outputs) {
    if (out.empty()) continue;
    std::error_code ec;
    const fs::path dir = out.parent_path().empty() ? fs::path(".") : out.parent_path();
    if (!fs::is_directory(dir, ec))
      throw OutputConflictError(out.string(), 0, "output directory '" + dir.string() + "' does not exist");
    if (fs::is_directory(out, ec)) throw OutputConflictError(out.string(), 0, "output is a directory");
    for (const fs::path& c : companion_files(out)) outs.push_back(named(c, out));
  }
  for (std::size_t o = 0; o < outs.size(); ++o) {
    for (const Named& in : ins)
      if (same_file(outs[o], in))
        throw OutputConflictError(outs[o].shown.string(), 0,
                                  "output " + describe(outs[o]) + " would overwrite input " + describe(in));
    for (std::size_t p = 0; p < o; ++p)
      if (same_file(outs[o], outs[p]))
        throw OutputConflictError(
            outs[o].shown.string(), 0,
            "output " + describe(outs[o]) + " is the same file as output " + describe(outs[p]));
  }
}

}  // namespace molar::io
