#pragma once
/// \file isolation.hpp
/// Process isolation for runs that may crash or hang (DESIGN.md, "Weak combinations fail safely";
/// the experiment grid runs every cell this way). The job runs in a forked child with an optional
/// address-space limit (setrlimit RLIMIT_AS) and a wall-clock timeout (the parent kills the child
/// with SIGKILL when it expires); the child sends a text payload (e.g. its stats JSON) back through a
/// pipe. The parent classifies the end: the job returned, the child died of a signal (`crashed`,
/// with the signal's name), or it ran out of time (`timeout`).
///
/// This is molar's one process-isolation implementation: the command line's --isolate, the
/// benchmark's per-measurement children and the property tests' crash containment all use it.
///
/// Limits, stated plainly: the job must not depend on threads started before the fork (a
/// multi-threaded parent should spawn the molar executable instead); a memory limit under AddressSanitizer
/// makes the sanitizer itself fail (it reserves terabytes of shadow address space), so callers should not
/// combine the two; files the child was writing when killed may be left behind under their temporary names.
#include <functional>
#include <string>

namespace molar::experiments {

struct IsolationLimits {
  double timeout_seconds = 0;  ///< 0 = no timeout
  std::size_t memory_mb = 0;   ///< 0 = no limit; else RLIMIT_AS of the child in MiB
};

struct IsolatedRun {
  enum class End { returned, crashed, timeout, fork_failed };
  End end = End::fork_failed;
  int exit_code = -1;              ///< the job's return value (End::returned), 0..255
  int signal = 0;                  ///< End::crashed: the signal that killed the child
  std::string signal_name;         ///< "SIGSEGV", …
  std::string payload;             ///< what the child wrote (possibly partial when it crashed)
  double seconds = 0;              ///< wall-clock time of the child
  std::size_t peak_rss_bytes = 0;  ///< the child's peak resident memory (wait4)
};

/// Runs `job` in a child process. The job writes its payload into the string it is given and
/// returns an exit code (0..255); an exception escaping the job ends the child with code 70 and the
/// exception's message as payload. The parent's state is never touched by the job.
IsolatedRun run_isolated(const std::function<int(std::string& payload)>& job, const IsolationLimits& limits);

/// "SIGSEGV" for SIGSEGV etc.; "signal N" for an unknown one.
std::string signal_name(int signal);

}  // namespace molar::experiments
