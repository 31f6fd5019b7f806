// The slot layouts of TetMesh (tet_mesh.hpp), and populating (and touching) the mesh arrays' pages
// ahead of their first write (TetMesh::prefault).
#include "molar/triangulation/tet_mesh.hpp"

#include <algorithm>
#include <atomic>
#include <cstdint>
#include <thread>
#include <vector>

#if defined(__linux__)
#include <sys/mman.h>
#include <unistd.h>
#endif

namespace molar::triangulation {

SlotLayout SlotLayout::for_mesh(std::uint64_t ids, std::uint64_t slots) noexcept {
  for (const SlotLayout l : slot_layouts)
    if (ids <= l.vertex_ids() && slots <= l.max_slots()) return l;
  return slot_layouts[2];
}

void TetMesh::set_layout(const SlotLayout& l) noexcept {
  kind_ = 2;
  for (std::int64_t k = 0; k < 3; ++k)
    if (slot_layouts[k].vertex_bits == l.vertex_bits && slot_layouts[k].high_bytes == l.high_bytes) kind_ = k;
}

void TetMesh::widen(std::size_t ids, std::size_t slots) {
  const SlotLayout wider = SlotLayout::for_mesh(std::max<std::uint64_t>(ids, layout().vertex_ids()),
                                                std::max<std::uint64_t>(slots, v_.size()));
  if (wider.vertex_bits == layout().vertex_bits) return;  // the widest already
  // Decoded in the old layout, then written in the new one: dead slots stay zero (dead), the free
  // list and the slot numbers stay as they were.
  const std::size_t count = v_.size(), capacity = std::max(v_.capacity(), slots);
  std::vector<Tet> vertices(count), codes(count);
  std::vector<char> dead(count);
  for (Index t = 0; t < count; ++t) {
    dead[t] = is_dead(t);
    vertices[t] = this->vertices(t);
    codes[t] = neighbours(t);
  }
  std::vector<Index> free;
  free.swap(free_);
  release_memory();
  v_resident_ = h_resident_ = Resident{};
  set_layout(wider);
  reserve(capacity);
  v_.resize(count);
  h_.resize(high_words(count));
  for (Index t = 0; t < count; ++t)
    if (!dead[t]) set_tet(t, vertices[t].data(), codes[t].data());
  free_.swap(free);
}

void prefault_for_writing(void* begin, std::size_t bytes, unsigned threads) noexcept {
#if defined(__linux__) && defined(MADV_POPULATE_WRITE)
  // Once the kernel has refused (EINVAL before 5.14, or a policy), the pages fault in on first write.
  static std::atomic<bool> refused{false};
  if (refused.load(std::memory_order_relaxed) || bytes == 0) return;
  static const std::uintptr_t page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  // The pages that hold any of the bytes: a page at either end may also hold other data, which a
  // populate leaves as it is (it faults the page in as a write would, without writing), so the
  // page shared by two consecutive calls is not left out by both.
  const std::uintptr_t first = reinterpret_cast<std::uintptr_t>(begin) / page;
  const std::uintptr_t last = (reinterpret_cast<std::uintptr_t>(begin) + bytes + page - 1) / page;
  const std::uintptr_t pages = last - first;
  // The pages wholly inside the range, which hold nothing of anyone else's.
  const std::uintptr_t inner_first = (reinterpret_cast<std::uintptr_t>(begin) + page - 1) / page;
  const std::uintptr_t inner_last = (reinterpret_cast<std::uintptr_t>(begin) + bytes) / page;
  // On this VM (Firecracker, paravirtualized paging) a populated page still costs about 4.7 µs at
  // its first access from user space (README, session 17): the populate alone left that cost to
  // whoever wrote the page first, which in the parallel rounds was the one thread appending the
  // workers' blocks (their zero fill), 0.2 s of a 1M uniform build on two threads. So each helper
  // also writes one byte per inner page of its part: a zero, into memory that holds no live data.
  const auto populate = [&](std::uintptr_t a, std::uintptr_t b) {
    if (b > a && madvise(reinterpret_cast<void*>(a * page), (b - a) * page, MADV_POPULATE_WRITE) != 0)
      refused.store(true, std::memory_order_relaxed);
    for (std::uintptr_t q = std::max(a, inner_first), end = std::min(b, inner_last); q < end; ++q)
      *reinterpret_cast<volatile unsigned char*>(q * page) = 0;
  };
  // A thread is worth its start (tens of microseconds) from a few MiB on.
  const std::uintptr_t parts =
      std::min<std::uintptr_t>(std::max(threads, 1u), std::max<std::uintptr_t>(1, pages / 1024));
  if (parts == 1) return populate(first, last);
  std::vector<std::thread> helpers;
  try {
    for (std::uintptr_t k = 1; k < parts; ++k)
      helpers.emplace_back(populate, first + pages * k / parts, first + pages * (k + 1) / parts);
  } catch (...) {  // no thread: the rest is populated here
    populate(first + pages * (helpers.size() + 1) / parts, last);
  }
  populate(first, first + pages / parts);
  for (auto& h : helpers) h.join();
#else
  (void)begin, (void)bytes, (void)threads;
#endif
}

}  // namespace molar::triangulation
