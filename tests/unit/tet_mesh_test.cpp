// TetMesh's arrays (tet_mesh.hpp): prefault makes the pages of the slots about to be appended
// resident without changing what the slots hold, so the parallel rounds' blocks are faulted in on
// the round's threads instead of by the thread that appends them.
#include "molar/triangulation/tet_mesh.hpp"

#include <gtest/gtest.h>
#include <sys/mman.h>
#include <unistd.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <vector>

namespace {

using namespace molar::triangulation;

/// Share of the whole pages inside [begin, begin + bytes) that are resident (mincore).
double resident_share(const void* begin, std::size_t bytes) {
  const std::uintptr_t page = static_cast<std::uintptr_t>(sysconf(_SC_PAGESIZE));
  const std::uintptr_t first = (reinterpret_cast<std::uintptr_t>(begin) + page - 1) / page;
  const std::uintptr_t last = (reinterpret_cast<std::uintptr_t>(begin) + bytes) / page;
  if (last <= first) return 1.0;
  std::vector<unsigned char> in(last - first);
  if (mincore(reinterpret_cast<void*>(first * page), (last - first) * page, in.data()) != 0) return -1.0;
  std::size_t n = 0;
  for (unsigned char c : in) n += c & 1u;
  return double(n) / double(in.size());
}

/// Slots in 2 MiB: the checks for "not resident" start this far beyond a populated range, since
/// with transparent huge pages set to `always` a fault may bring in the whole 2 MiB page around it.
constexpr std::size_t huge_page_slots = (std::size_t{2} << 20) / sizeof(Tet);

bool kernel_populates() {
#if defined(MADV_POPULATE_WRITE)
  void* p = mmap(nullptr, 4096, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  const bool ok = p != MAP_FAILED && madvise(p, 4096, MADV_POPULATE_WRITE) == 0;
  if (p != MAP_FAILED) munmap(p, 4096);
  return ok;
#else
  return false;
#endif
}

// Catches: prefault doing nothing (the rounds' blocks faulted in serially again), or populating
// beyond what it was asked for (resident memory that the mesh never uses counts in the peak).
TEST(TetMesh, PrefaultMakesTheNextSlotsResidentAndNoMore) {
  if (!kernel_populates()) GTEST_SKIP() << "the kernel has no MADV_POPULATE_WRITE (Linux 5.14+)";
  constexpr std::size_t reserved = std::size_t{1} << 22;  // 64 MiB per array: fresh mappings
  TetMesh mesh;
  mesh.reserve(reserved);  // the plain layout: 16 bytes of high parts per slot, as many as vertex words
  const Tet* v = mesh.vertex_words().data();
  const Index* n = mesh.high_parts();
  // (Not the first pages: an allocator may write there, as ASan fills the first 4 KiB.)
  const std::size_t later = std::size_t{1} << 20;
  ASSERT_EQ(resident_share(v + later, (reserved - later) * sizeof(Tet)), 0.0)
      << "the reservation is not fresh";

  // append_dead populates one block ahead on its thread.
  const Index first = mesh.append_dead(TetMesh::grow_block);
  EXPECT_EQ(first, 0u);
  EXPECT_EQ(resident_share(v, TetMesh::prefault_block * sizeof(Tet)), 1.0);
  EXPECT_EQ(resident_share(n, 4 * TetMesh::prefault_block * sizeof(Index)), 1.0);
  EXPECT_EQ(resident_share(v + later, later * sizeof(Tet)), 0.0);

  // The rounds' call: a million slots on two threads, resident before they are appended.
  mesh.prefault(later, 2);
  const std::size_t from = mesh.slots();
  EXPECT_EQ(resident_share(v + from, later * sizeof(Tet)), 1.0);
  EXPECT_EQ(resident_share(n + 4 * from, 4 * later * sizeof(Index)), 1.0);
  EXPECT_EQ(resident_share(v + from + later + huge_page_slots, later * sizeof(Tet)), 0.0);
  EXPECT_EQ(resident_share(n + 4 * (from + later + huge_page_slots), 4 * later * sizeof(Index)), 0.0);

  // Appending afterwards gives dead slots, as without it.
  const Index t = mesh.append_dead(later);
  EXPECT_EQ(t, from);
  EXPECT_TRUE(mesh.is_dead(t));
  EXPECT_TRUE(mesh.is_dead(static_cast<Index>(from + later - 1)));
}

// Appended slots are dead as resize leaves them (zeros), with no pass that marks them; a written
// slot is alive, and released (or marked by a parallel worker) it is dead again. Catches a dead
// test that looks for no_index in the first word alone (a zeroed slot would pass for a tetrahedron
// on vertex 0), and a release or worker's mark that writes one word (one word never makes two
// equal: the worker's mark did, when the dead test was the first word's no_index).
TEST(TetMesh, AppendedAndReleasedSlotsAreDeadAndWrittenOnesAlive) {
  for (const std::size_t ids : {std::size_t{1000}, std::size_t{3} << 20, std::size_t{1} << 25}) {
    SCOPED_TRACE(ids);
    TetMesh mesh;
    mesh.configure(ids, 1024);
    mesh.reserve(1024);
    const Index first = mesh.append_dead(200);
    for (Index t = first; t < first + 200; ++t) ASSERT_TRUE(mesh.is_dead(t)) << "slot " << t;
    const Index a = mesh.allocate(), b = mesh.allocate();
    const Index quad[4] = {0, 1, 2, infinite_vertex};
    for (Index t : {a, b}) {
      for (int i = 0; i < 4; ++i) mesh.set_vertex(t, i, quad[i]);
      EXPECT_FALSE(mesh.is_dead(t));
    }
    mesh.release(a);
    EXPECT_TRUE(mesh.is_dead(a));
    EXPECT_FALSE(mesh.is_dead(b));
    EXPECT_EQ(mesh.allocate(), a);  // reused first
    const std::size_t alive = mesh.alive();
    mesh.mark_dead_shared(b);
    EXPECT_TRUE(mesh.is_dead(b));
    EXPECT_EQ(mesh.alive(), alive);  // b is not on the free list: its worker keeps it
  }
}

// prefault_for_writing also writes into the pages wholly inside its range (a zero per page: the
// first access from user space has its own cost on this VM), on its threads. Catches: a write into
// a page the range only shares, which may hold someone else's data (the bytes before and after
// the range here), or pages inside left unpopulated.
TEST(TetMesh, PrefaultForWritingLeavesTheBytesAroundItsRangeAlone) {
  if (!kernel_populates()) GTEST_SKIP() << "the kernel has no MADV_POPULATE_WRITE (Linux 5.14+)";
  const std::size_t page = static_cast<std::size_t>(sysconf(_SC_PAGESIZE)), pages = 4096;
  void* map = mmap(nullptr, pages * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(map, MAP_FAILED);
  auto* bytes = static_cast<unsigned char*>(map);
  // The range starts and ends inside a page; the pages at its ends hold the pattern around it.
  const std::size_t from = page + 100, to = (pages - 2) * page + 3000;
  for (std::size_t k : {std::size_t{0}, page}) std::fill(bytes + k, bytes + k + page, 0xAB);
  for (std::size_t k : {(pages - 2) * page, (pages - 1) * page}) std::fill(bytes + k, bytes + k + page, 0xAB);
  prefault_for_writing(bytes + from, to - from, 2);
  std::size_t changed = 0;
  for (std::size_t k = 0; k < from; ++k) changed += bytes[k] != 0xAB;
  for (std::size_t k = to; k < pages * page; ++k) changed += bytes[k] != 0xAB;
  EXPECT_EQ(changed, 0u) << "bytes outside the range changed";
  EXPECT_EQ(resident_share(bytes + from, to - from), 1.0);
  munmap(map, pages * page);
}

// Asking beyond the reservation populates nothing: the append reallocates, and the copy writes the
// new allocation's pages. The new allocation is populated from its size on.
TEST(TetMesh, PrefaultLeavesAnOutgrownAllocationAlone) {
  if (!kernel_populates()) GTEST_SKIP() << "the kernel has no MADV_POPULATE_WRITE (Linux 5.14+)";
  const std::size_t reserved = std::size_t{1} << 22, later = std::size_t{1} << 20;
  TetMesh mesh;
  mesh.reserve(reserved);
  const Tet* old = mesh.vertex_words().data();
  mesh.prefault(reserved + 1, 2);
  EXPECT_EQ(resident_share(old + later, (reserved - later) * sizeof(Tet)), 0.0);
  mesh.append_dead(reserved);
  mesh.append_dead(1);  // reallocates, to twice the size (libstdc++ and libc++ both)
  ASSERT_EQ(mesh.slots(), reserved + 1);
  EXPECT_TRUE(mesh.is_dead(static_cast<Index>(reserved)));
  const auto& v = mesh.vertex_words();
  ASSERT_NE(v.data(), old);
  ASSERT_GE(v.capacity(), reserved + 1 + 2 * later);
  mesh.prefault(later, 2);
  EXPECT_EQ(resident_share(v.data() + reserved + 1, later * sizeof(Tet)), 1.0);
  EXPECT_EQ(resident_share(v.data() + reserved + 1 + later + huge_page_slots, later * sizeof(Tet)), 0.0);
}

// The three slot layouts: the narrowest that holds the ids and slots is chosen, and every vertex and
// neighbour code written reads back, the largest ones and the specials (ghost, no_index) included,
// without disturbing the slot's other fields or its neighbours' slots. Catches a field that spills
// into the next field or slot (the high parts' last field is read through the slot's last word), a
// code that loses its top bit, a vertex write that clears the code's low bits, and a widening (more
// vertex ids or more slots than the layout holds) that loses what the slots held.
TEST(TetMesh, EveryLayoutHoldsWhatIsWrittenAndWidensWithoutLoss) {
  EXPECT_EQ(SlotLayout::for_mesh(1000, 8000).slot_bytes(), 24u);
  EXPECT_EQ(SlotLayout::for_mesh((1u << 21) - 2, 8000).slot_bytes(), 24u);
  EXPECT_EQ(SlotLayout::for_mesh((1u << 21) - 1, 8000).slot_bytes(), 28u);
  EXPECT_EQ(SlotLayout::for_mesh(1000, (1u << 25) - 1).slot_bytes(), 24u);
  EXPECT_EQ(SlotLayout::for_mesh(1000, 1u << 25).slot_bytes(), 28u);
  EXPECT_EQ(SlotLayout::for_mesh((1u << 24) - 2, 1u << 29).slot_bytes(), 28u);
  EXPECT_EQ(SlotLayout::for_mesh((1u << 24) - 1, 8000).slot_bytes(), 32u);

  std::uint64_t state = 12345;
  const auto next = [&] {
    state = state * 6364136223846793005u + 1442695040888963407u;
    return static_cast<Index>(state >> 32);
  };
  for (const SlotLayout l : {SlotLayout{21, 8}, SlotLayout{24, 12}, SlotLayout{}}) {
    SCOPED_TRACE(l.slot_bytes());
    const Index top_vertex = static_cast<Index>(l.vertex_ids() - 1);
    const Index top_code = static_cast<Index>(std::min<std::uint64_t>(4 * l.max_slots() - 1, no_index - 1));
    TetMesh mesh;
    mesh.configure(l.vertex_ids(), std::min<std::uint64_t>(l.max_slots(), 1u << 20));
    ASSERT_EQ(mesh.layout().slot_bytes(), l.slot_bytes());
    constexpr Index count = 300;
    mesh.append_dead(count);
    std::vector<Tet> vertices(count), codes(count);
    const auto pick = [&](Index top, Index special) {
      const Index r = next();
      return r % 7 == 0 ? top : r % 7 == 1 ? special : r % 7 == 2 ? 0 : r % (top + 1u);
    };
    for (Index t = 0; t < count; ++t) {
      std::set<Index> used;
      for (int i = 0; i < 4; ++i) {
        Index x;
        do x = pick(top_vertex, infinite_vertex);
        while (!used.insert(x).second);
        vertices[t][i] = x;
        codes[t][i] = pick(top_code, no_index);
      }
      mesh.set_tet(t, vertices[t].data(), codes[t].data());
    }
    // Single fields rewritten, in a random order of slots, fields and kinds.
    for (int k = 0; k < 2000; ++k) {
      const Index t = next() % count;
      const int i = static_cast<int>(next() % 4);
      if (next() % 2) {
        codes[t][i] = pick(top_code, no_index);
        mesh.set_neighbour(t, i, codes[t][i]);
      } else {
        const Index x = pick(top_vertex, infinite_vertex);
        if (std::find(vertices[t].begin(), vertices[t].end(), x) != vertices[t].end()) continue;
        vertices[t][i] = x;
        mesh.set_vertex(t, i, x);
      }
    }
    const auto expect_all = [&](const TetMesh& m) {
      for (Index t = 0; t < count; ++t) {
        ASSERT_FALSE(m.is_dead(t)) << t;
        ASSERT_EQ(m.vertices(t), vertices[t]) << t;
        const int g = static_cast<int>(std::find(vertices[t].begin(), vertices[t].end(), infinite_vertex) -
                                       vertices[t].begin());
        ASSERT_EQ(m.ghost_slot(t), g) << t;
        for (int i = 0; i < 4; ++i) {
          ASSERT_EQ(m.vertex(t, i), vertices[t][i]) << t << " " << i;
          ASSERT_EQ(m.vertex_shared(t, i), vertices[t][i]) << t << " " << i;
          ASSERT_EQ(m.neighbour(t, i), codes[t][i]) << t << " " << i;
        }
      }
    };
    expect_all(mesh);
    if (l.vertex_bits == 32) continue;
    // Widening keeps every slot, dead ones dead: for more vertex ids, then for more slots.
    mesh.release(7);
    ASSERT_TRUE(mesh.is_dead(7));
    const Index slot7 = mesh.allocate();
    ASSERT_EQ(slot7, 7u);
    mesh.set_tet(7, vertices[7].data(), codes[7].data());
    mesh.ensure_vertex_ids(l.vertex_ids() + 1);
    EXPECT_GT(mesh.layout().vertex_bits, l.vertex_bits);
    expect_all(mesh);
    if (l.vertex_bits == 21) {
      TetMesh grown;
      grown.configure(1000, 1000);
      grown.append_dead(count);
      for (Index t = 0; t < count; ++t) grown.set_tet(t, vertices[t].data(), codes[t].data());
      grown.append_dead((std::size_t{1} << 25) - count);  // past 24 bytes' 2^25 − 1 slots
      EXPECT_EQ(grown.layout().slot_bytes(), 28u);
      expect_all(grown);
      EXPECT_TRUE(grown.is_dead(static_cast<Index>(grown.slots() - 1)));
    }
  }
}

}  // namespace
