// Splitting a range over threads (std::thread): the checker's passes, the spatial sort's steps and
// take()'s compaction each write only their own part, so the result is that of one thread.
#pragma once

#include <algorithm>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace molar::triangulation {

/// Runs body(k, begin, end) for k = 0 .. parts-1 on the contiguous ranges [begin, end) that split
/// [0, n) evenly, one thread per part (part 0 on the calling thread). An exception in any part is
/// rethrown here after every thread has finished.
template <class Body>
void in_parallel(unsigned parts, std::size_t n, const Body& body) {
  const auto bound = [&](unsigned k) { return n * k / parts; };
  if (parts <= 1) {
    body(0u, std::size_t{0}, n);
    return;
  }
  std::vector<std::exception_ptr> errors(parts);
  std::vector<std::thread> pool;
  pool.reserve(parts - 1);
  const auto guarded = [&](unsigned k) {
    try {
      body(k, bound(k), bound(k + 1));
    } catch (...) {
      errors[k] = std::current_exception();
    }
  };
  for (unsigned k = 1; k < parts; ++k) pool.emplace_back(guarded, k);
  guarded(0);
  for (std::thread& t : pool) t.join();
  for (const std::exception_ptr& e : errors)
    if (e) std::rethrow_exception(e);
}

/// The number of parts worth a thread each for n items when a thread's start costs about as much as
/// `min_part` items' work: between 1 and `threads`.
inline unsigned parts_for(std::size_t n, unsigned threads, std::size_t min_part) noexcept {
  return static_cast<unsigned>(std::clamp<std::size_t>(n / min_part, 1, std::max(1u, threads)));
}

}  // namespace molar::triangulation
