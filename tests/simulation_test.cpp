// Simulation-level properties: no heap allocation per step in the hot path; each thread count
// keeps its own cuts.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <cstdlib>
#include <cstring>
#include <new>
#include <vector>

#include "hex_lattice.h"
#include "simulation.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// Every form of new that a library may call takes its memory from malloc, so that the
// replaced delete's free() always matches (AddressSanitizer checks that it does). GCC's
// -Wmismatched-new-delete cannot see that these are the replacements and warns on free().
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t size) {
  ++g_allocations;
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* operator new(std::size_t size, const std::nothrow_t&) noexcept {
  ++g_allocations;
  return std::malloc(size ? size : 1);
}
void* operator new[](std::size_t size) { return operator new(size); }
void* operator new[](std::size_t size, const std::nothrow_t& tag) noexcept {
  return operator new(size, tag);
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete(void* p, const std::nothrow_t&) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, const std::nothrow_t&) noexcept { std::free(p); }
#pragma GCC diagnostic pop

using namespace rolldem;

namespace {

Simulation compressed_lattice(const ContactParams& p) {
  Simulation sim(5e-4);
  sim.grain_contact = sim.wall_contact = p;
  HexLatticeDef def;
  def.columns = 20;
  def.rows = 12;
  def.compression = 1e-4;
  def.hold_perimeter = true;
  add_hex_lattice(sim, def);
  // A little motion so that contacts slide and rotate.
  for (std::size_t i = 0; i < sim.grains.size(); ++i)
    if (!sim.grains.held[i]) sim.grains.omega[i] = (i % 7) - 3.0;
  sim.dt = 2e-7;
  return sim;
}

}  // namespace

TEST(Simulation, NoHeapAllocationPerStep) {
  // On 1 and 2 threads, with the plates' friction on the lowest grains (which the integrator's
  // threads apply) and without. On 2 threads the cuts may move (thread_balance.h): the step
  // after a move lays the blocks out anew, and its buffers may grow then; no other step
  // allocates.
  for (const bool plates : {false, true})
    for (const int threads : {1, 2}) {
      Simulation sim = compressed_lattice(ContactParams{});
      sim.threads = threads;
      for (std::size_t i = 0; plates && i < sim.grains.size(); ++i)
        if (sim.grains.y[i] < 0.006)
          sim.plates.contacts.push_back({static_cast<std::uint32_t>(i), -1});
      ASSERT_EQ(sim.plates.contacts.empty(), !plates);
      sim.run(50);  // the first steps build the pair list and size every buffer
      long allocated = 0;
      int relaid = 0;
      std::uint64_t cuts_before = sim.thread_balance().version();
      for (int s = 0; s < 500; ++s) {
        const std::uint64_t cuts = sim.thread_balance().version();  // (copies: allocates)
        const long before = g_allocations.load();
        sim.step();
        const long step_allocated = g_allocations.load() - before;
        if (cuts == cuts_before)
          allocated += step_allocated;
        else
          ++relaid;
        cuts_before = cuts;
      }
      EXPECT_EQ(allocated, 0) << "steps allocated on the heap, " << threads << " threads, plates "
                              << plates << " (" << relaid << " steps laid the blocks out anew)";
      EXPECT_GT(sim.last_step().active_contacts, 600u);
    }
}

TEST(Simulation, EachThreadCountKeepsItsOwnCuts) {
  Simulation sim = compressed_lattice(ContactParams{});
  sim.threads = 2;
  EXPECT_EQ(sim.thread_balance().threads(), 2);
  EXPECT_EQ(sim.thread_balance().version(), 0u) << "cuts other than even before a step on 2";
  // The cuts move once a window's timings predict a step 1% shorter (thread_balance.h): on two
  // threads of a shared machine, within a few windows.
  for (int window = 0; window < 40 && sim.thread_balance().version() == 0; ++window)
    sim.run(ThreadBalance::kWindow);
  if (sim.thread_balance().version() == 0)
    GTEST_SKIP() << "the two threads' timings never moved the cuts";
  const ThreadBalance two = sim.thread_balance();
  sim.threads = 1;
  sim.run(3);
  EXPECT_EQ(sim.thread_balance().threads(), 1);
  sim.threads = 2;
  const ThreadBalance again = sim.thread_balance();
  EXPECT_EQ(again.version(), two.version()) << "2 threads' cuts started afresh after 1 thread";
  for (int k = 0; k < 2; ++k) EXPECT_EQ(again.share(k), two.share(k));
}

TEST(Simulation, PlateContactsOutOfGrainOrderGiveTheSameMotion) {
  // The integrator's threads apply the plates' friction only to contacts listed in grain order
  // (Simulation::step); others are applied before the leapfrog, on the caller. Each of these
  // grains has one contact, so both orders move the grains the same, bit for bit, on 1 and 2
  // threads (the stats' sums are added in the contacts' order, which differs).
  const auto run = [](bool reversed, int threads) {
    Simulation sim = compressed_lattice(ContactParams{});
    sim.threads = threads;
    sim.plates.mu = 0.3;
    sim.plates.law = {1e5, 1.0};
    for (std::size_t i = 0; i < sim.grains.size(); ++i)
      if (sim.grains.y[i] < 0.006) {
        sim.grains.held[i] = hold_y;  // free to slide on the plate
        sim.grains.vx[i] = 0.01 * static_cast<double>(i % 5);
        sim.plates.contacts.push_back({static_cast<std::uint32_t>(i), -1});
      }
    if (reversed) std::reverse(sim.plates.contacts.begin(), sim.plates.contacts.end());
    EXPECT_EQ(plate_contacts_in_grain_order(sim.plates), !reversed);
    sim.run(200);
    std::vector<double> state;
    for (std::size_t i = 0; i < sim.grains.size(); ++i)
      for (double v : {sim.grains.x[i], sim.grains.vx[i], sim.grains.omega[i]}) state.push_back(v);
    return state;
  };
  const std::vector<double> want = run(false, 1);
  Simulation without = compressed_lattice(ContactParams{});
  for (std::size_t i = 0; i < without.grains.size(); ++i)
    if (without.grains.y[i] < 0.006) {
      without.grains.held[i] = hold_y;
      without.grains.vx[i] = 0.01 * static_cast<double>(i % 5);
    }
  without.run(200);
  std::size_t moved = 0;  // grains whose motion the plates' friction changed
  for (std::size_t i = 0; i < without.grains.size(); ++i)
    moved += without.grains.vx[i] != want[3 * i + 1];
  EXPECT_GT(moved, 10u) << "the plates' friction should change the motion";
  for (const bool reversed : {false, true})
    for (const int threads : {1, 2}) {
      const std::vector<double> got = run(reversed, threads);
      ASSERT_EQ(got.size(), want.size());
      EXPECT_EQ(std::memcmp(got.data(), want.data(), want.size() * sizeof(double)), 0)
          << (reversed ? "reversed, " : "in order, ") << threads << " threads";
    }
}
