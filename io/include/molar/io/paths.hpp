#pragma once
/// \file paths.hpp
/// Outputs never overwrite inputs: a command checks its file names before any work, so that
/// `molar delaunay in.node -o in.node` or `molar check c.vtu --json c.vtu` is a usage error (exit 2)
/// instead of a destroyed input.
#include <filesystem>
#include <span>
#include <string>
#include <vector>

#include "molar/io/error.hpp"

namespace molar::io {

/// An output names an input or another output, or cannot be created where it is asked for. Exit
/// code 2 at the CLI, like every InputError; `file()` is the output.
class OutputConflictError : public InputError {
 public:
  using InputError::InputError;
};

/// The files a read or a write of `file` touches: `file` itself, and for TetGen's pair (.node,
/// .ele) the other one too, since write_mesh writes both and read_mesh reads both.
std::vector<std::filesystem::path> companion_files(const std::filesystem::path& file);

/// Throws OutputConflictError when an output (or a companion of one, companion_files) is the same
/// file as an input or as another output, or when an output's directory does not
/// exist or the output is a directory. "The same file" is by identity, not by spelling: for files
/// that exist std::filesystem::equivalent (so hard links and symbolic links are caught), otherwise
/// the weakly canonical path with dangling symbolic links followed (so `./a` and `a` are caught).
/// Empty paths (an option not given) are skipped. Call it before any work.
void require_distinct_files(std::span<const std::filesystem::path> inputs,
                            std::span<const std::filesystem::path> outputs);

}  // namespace molar::io
