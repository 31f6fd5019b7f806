#pragma once
/// \file prefault.hpp
/// Fresh memory made resident before its first write, on the threads that will use it.
///
/// What a fresh page costs on the machines this runs on (Firecracker VMs, paravirtualized paging;
/// README "session 17"): about 4.7 µs at its first access from user space, even once populated,
/// and populating first (`madvise(MADV_POPULATE_WRITE)`) costs less than faulting page by page
/// (112 MB: 22 + 142 ms against 255 ms). So a large array is populated and touched before the
/// zero fill of its resize, and on several threads where the caller has them; the fill then
/// writes resident pages (a second write of 112 MB: 3 ms).
#include <cstddef>
#include <vector>

namespace molar::triangulation {

/// Makes the pages holding [begin, begin + bytes) resident and writable, split over `threads`
/// threads (Linux `madvise(MADV_POPULATE_WRITE)`, 5.14 and later; elsewhere, or where the kernel
/// refuses, nothing: the first write faults a page in as before), then writes a zero byte into each
/// page wholly inside the range, on the same threads. The memory must be allocated (private
/// anonymous memory, as the heap's) and [begin, begin + bytes) must hold no live data (an array's
/// capacity beyond its size); no byte of the pages' other bytes changes.
void prefault_for_writing(void* begin, std::size_t bytes, unsigned threads) noexcept;

/// v.reserve(n), and when that allocates at least `min_bytes` beyond v's size, the pages from
/// v.size() to n made resident on `threads` threads (prefault_for_writing): the resize or assign
/// to n that the caller does next writes resident memory. Nothing more when v already has room.
template <class T>
void reserve_resident(std::vector<T>& v, std::size_t n, unsigned threads, std::size_t min_bytes = 1 << 20) {
  if (n <= v.capacity()) return;
  v.reserve(n);
  if ((n - v.size()) * sizeof(T) >= min_bytes)
    prefault_for_writing(v.data() + v.size(), (n - v.size()) * sizeof(T), threads);
}

}  // namespace molar::triangulation
