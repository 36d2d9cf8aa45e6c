#include "integrator.h"

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <type_traits>

#include "thread_team.h"
#include "tree_sum.h"

namespace rolldem {

const char* integrator_name(Integrator method) {
  switch (method) {
    case Integrator::leapfrog: return "leapfrog";
    case Integrator::velocity_verlet: return "velocity-verlet";
    case Integrator::euler: return "euler";
  }
  return "?";
}

Vec2 BodyForce::at(double t) const {
  const double value = ramp_rate > 0.0 ? std::min(magnitude, ramp_rate * t) : magnitude;
  return value * direction;
}

namespace {

// Grains in groups of kLanes (8), each group in vectors of kWidth doubles of GCC's vector
// extension, the build's register width: one AVX-512 vector of eight in the x86-64-v4 build, two
// AVX2 ones of four in the x86-64-v3 build, four SSE2 ones of two in the baseline build
// (simd_level.h). (Vectors of eight in every build left the AVX2 and SSE2 ones 16 registers
// for eight fields, six loads and their work: they spilled most of it, 15-16 ns a grain against
// 2.7 in the AVX-512 build; docs/benchmarks.md, session 25.) Each lane does the scalar code's
// operations in the same order (IEEE, and -ffp-contract=off fuses none), so every build gives
// the same bits. A value of these types must not cross a call that is not inlined: the builds
// pass vectors differently (in a register, or in memory), so every function below that takes
// or returns one is always_inline, at every optimization level (this is GCC's -Wpsabi note,
// silenced for this file in CMakeLists.txt).
constexpr std::size_t kLanes = 8;
template <int kWidth>
struct MaskOf {
  typedef std::int64_t type __attribute__((vector_size(8 * kWidth)));
};
// A lane's values (T FieldVector<kWidth>) and its mask, or (T double) one grain's.
template <class T>
struct VectorTraits {
  static constexpr int kWidth = sizeof(T) / sizeof(double);
  using Mask = typename MaskOf<kWidth>::type;
};
template <>
struct VectorTraits<double> {
  static constexpr int kWidth = 1;
  using Mask = bool;
};

// held ? a : b, grain by grain or lane by lane, for held_dof's masks (each lane all ones or all
// zeros): as bit operations (a cast between vectors of one size keeps the bits) in vectors of
// fewer than eight lanes, where GCC otherwise compares each 64-bit mask with zero (SSE2 has no
// such compare: one lane at a time, through the scalar registers, with branches).
template <class T, class Mask>
[[gnu::always_inline]] inline T select(Mask held, T a, T b) {
  if constexpr (std::is_same_v<T, double> || VectorTraits<T>::kWidth == 8) {
    return held ? a : b;
  } else {
    return (T)((held & (Mask)a) | (~held & (Mask)b));
  }
}

// One degree of freedom's work this step (J).
template <class T>
struct DofWork {
  T kinetic_mean, external, boundary;
};

// One degree of freedom (T: double, or Lanes with Mask LaneMask): returns the new velocity and
// books its work (the applied load's is external; the contact load's is the force pass's
// business). Branch-free: a held degree keeps its velocity and its support's work is booked.
template <Integrator M, class T, class Mask>
[[gnu::always_inline]] inline T advance_dof(T v_old, T inertia, T contact_load, T applied_load,
                                            Mask held, double dt, DofWork<T>& work) {
  const T load = contact_load + applied_load;
  T v_free, v_whole_free;
  if constexpr (M == Integrator::velocity_verlet) {
    v_whole_free = v_old + 0.5 * dt * load / inertia;
    v_free = v_whole_free + 0.5 * dt * load / inertia;
  } else {
    v_free = v_whole_free = v_old + dt * load / inertia;
  }
  const T v_new = select(held, v_old, v_free);
  const T v_whole_step = select(held, v_old, v_whole_free);
  const T mean_displacement = 0.5 * (v_old + v_new) * dt;
  work.external = applied_load * mean_displacement;
  // The support supplies whatever keeps the prescribed velocity: m dv/dt - (all loads), where
  // dv = 0 exactly.
  const T support = (0.0 - contact_load) - applied_load;
  work.boundary = select(held, support * mean_displacement, T{});
  if constexpr (M == Integrator::leapfrog)
    work.kinetic_mean = 0.25 * inertia * (v_old * v_old + v_new * v_new);
  else if constexpr (M == Integrator::velocity_verlet)
    work.kinetic_mean = 0.5 * inertia * v_whole_step * v_whole_step;
  else
    work.kinetic_mean = 0.5 * inertia * v_new * v_new;
  return v_new;
}

// What one step reads and writes (grains.h; the kick's loads): the grains' records (x, y, vx,
// vy, omega, r, theta, m; grain_records.h) and the arrays beside them.
struct StepArrays {
  double* records;
  const double *I, *fx_ext, *fy_ext, *moment_ext;  // the external loads null when none
  const double* contact_loads;  // load records (grain_loads.h); null when not kicked
  const std::uint8_t* held;
};

// A chunk's work sums, a lane each: grain begin + kLanes q + l adds to lane l, grain after grain;
// the lanes are then added by tree_sum8. Lane l is element l % kWidth of part l / kWidth.
template <int kWidth>
struct LaneWork {
  static constexpr int kParts = kLanes / kWidth;
  FieldVector<kWidth> kinetic_mean[kParts]{}, external[kParts]{}, boundary[kParts]{};
};

static_assert(kLanes == 8, "the lanes are added by tree_sum8");

// The eight lanes of `parts` added in tree_sum8's order.
template <int kWidth>
[[gnu::always_inline]] inline double sum_lanes(
    const FieldVector<kWidth> (&parts)[kLanes / kWidth]) {
  double lanes[kLanes];
  std::memcpy(lanes, parts, sizeof lanes);
  return tree_sum8(lanes);
}

// Reads (T double) one value at `p`, or (T a vector) that many consecutive ones.
template <class T>
[[gnu::always_inline]] inline T load(const double* p) {
  T v;
  load_vector(p, v);
  return v;
}

// The records of grain i (T double) or of grains i .. i + kWidth - 1 (T FieldVector<kWidth>:
// grain_records.h's transposes) as their eight fields, slot by slot; and back.
static_assert(kLanes == kGrainRecordDoubles);
template <class T>
[[gnu::always_inline]] inline void load_records(const double* records, std::size_t i,
                                                T (&fields)[kGrainRecordDoubles]) {
  if constexpr (std::is_same_v<T, double>) {
    for (std::size_t k = 0; k < kGrainRecordDoubles; ++k)
      fields[k] = records[kGrainRecordDoubles * i + k];
  } else {
    load_fields<VectorTraits<T>::kWidth>(records + kGrainRecordDoubles * i, fields);
  }
}
template <class T>
[[gnu::always_inline]] inline void store_records(double* records, std::size_t i,
                                                 const T (&fields)[kGrainRecordDoubles]) {
  if constexpr (std::is_same_v<T, double>) {
    for (std::size_t k = 0; k < kGrainRecordDoubles; ++k)
      records[kGrainRecordDoubles * i + k] = fields[k];
  } else {
    store_fields<VectorTraits<T>::kWidth>(records + kGrainRecordDoubles * i, fields);
  }
}

// The contact loads of grain i (T double) or of grains i .. i + kWidth - 1 (T FieldVector<kWidth>)
// from their load records.
template <class T>
[[gnu::always_inline]] inline void load_loads(const double* records, std::size_t i, T& fx, T& fy,
                                              T& moment) {
  const double* const at = records + kLoadRecordDoubles * i;
  if constexpr (std::is_same_v<T, double>) {
    fx = at[load_fx], fy = at[load_fy], moment = at[load_moment];
  } else {
    load_contact_loads<VectorTraits<T>::kWidth>(at, fx, fy, moment);
  }
}

// The held bits of grain i (T double: its byte) or of grains i .. i + kWidth - 1 (T a vector:
// their kWidth bytes as one word, grain l's in bits 8 l to 8 l + 7, in every 64-bit lane; up to
// four grains, in every 32-bit half of one).
static_assert(__BYTE_ORDER__ == __ORDER_LITTLE_ENDIAN__, "grain l's byte in bits 8 l to 8 l + 7");
template <int kWidth>
struct HeldWordOf {  // (SSE2 compares no 64-bit integers; 32-bit halves it does)
  typedef std::int32_t type __attribute__((vector_size(8 * kWidth)));
};
template <>
struct HeldWordOf<8> {
  using type = MaskOf<8>::type;
};
template <class T>
[[gnu::always_inline]] inline auto load_held(const std::uint8_t* held, std::size_t i) {
  if constexpr (std::is_same_v<T, double>) {
    return held[i];
  } else {
    constexpr int kWidth = VectorTraits<T>::kWidth;
    using Word = typename HeldWordOf<kWidth>::type;
    using Element = std::remove_reference_t<decltype(Word{}[0])>;
    std::conditional_t<kWidth == 8, std::uint64_t, std::uint32_t> bytes = 0;
    std::memcpy(&bytes, held + i, kWidth);
    Word word = Word{} + static_cast<Element>(bytes);
    // Kept as the one broadcast it is: without this (empty) barrier GCC folded it into its
    // uses and built the AVX-512 word lane by lane, eight masked loads a group (the leapfrog
    // 1 us a step slower on the dense panel).
    __asm__("" : "+v"(word));
    return word;
  }
}

// Whether a grain's (T double) or each lane's degree of freedom `dof` is held, from load_held:
// each lane (or both halves of it) tests its grain's bit in the word, so that a lane's mask is
// all ones or all zeros. A broadcast, an and and a compare for the lanes; their bytes widened
// lane by lane were ~20 scalar instructions a group of eight, and the SSE2 build's 64-bit
// compares ~10 more a pair.
template <class T, class Held>
[[gnu::always_inline]] inline typename VectorTraits<T>::Mask held_dof(Held held, HeldDof dof) {
  if constexpr (std::is_same_v<T, double>) {
    return (held & dof) != 0;
  } else {
    constexpr int kWidth = VectorTraits<T>::kWidth;
    constexpr int kPerLane = kWidth == 8 ? 1 : 2;  // the word's elements a lane
    using Element = std::remove_reference_t<decltype(held[0])>;
    Held dof_bit;  // lane l's bit: dof << 8 l
    for (int e = 0; e < kWidth * kPerLane; ++e)
      dof_bit[e] = static_cast<Element>(static_cast<Element>(dof) << (8 * (e / kPerLane)));
    return reinterpret_cast<typename VectorTraits<T>::Mask>((held & dof_bit) != 0);
  }
}

// Adds one grain's three terms (T double, into lane l) or kWidth grains' (T a vector, into the
// part of lanes l .. l + kWidth - 1) to `sum`: x, then y, then theta.
template <int kWidth, class T>
[[gnu::always_inline]] inline void add_terms(FieldVector<kWidth> (&sum)[kLanes / kWidth],
                                             std::size_t l, const T& x, const T& y,
                                             const T& theta) {
  FieldVector<kWidth>& part = sum[l / kWidth];
  if constexpr (std::is_same_v<T, double>) {
    part[l % kWidth] += x;
    part[l % kWidth] += y;
    part[l % kWidth] += theta;
  } else {
    part += x;
    part += y;
    part += theta;
  }
}

// Grain i (T double, lane l) or grains i .. i + kWidth - 1 (T FieldVector<kWidth>, lanes l ..):
// advanced, their work into `work`. Unkicked (kKicked false), no load acts; kicked without
// external loads (kExternal false), the applied load is the body force alone, from a zero in
// their place (0 + m g, the same bits as a stored zero).
// Their new x, y and their r are also written to `staged` (x, y, r: AfterAdvance's arrays) from
// element `at`.
using Staged = double[3][kAfterAdvanceBlock];
template <Integrator M, int kWidth, bool kKicked, bool kExternal, class T>
[[gnu::always_inline]] inline void advance_grains(const StepArrays& a, std::size_t i, std::size_t l,
                                                  Vec2 body, double dt, LaneWork<kWidth>& work,
                                                  Staged& staged, std::size_t at) {
  const auto held = load_held<T>(a.held, i);
  T grain[kGrainRecordDoubles];
  load_records(a.records, i, grain);
  const T m = grain[slot_m];
  T fx{}, fy{}, moment{};
  if constexpr (kKicked) load_loads(a.contact_loads, i, fx, fy, moment);
  const T ax = kKicked ? (kExternal ? load<T>(a.fx_ext + i) : T{}) + m * body.x : T{};
  const T ay = kKicked ? (kExternal ? load<T>(a.fy_ext + i) : T{}) + m * body.y : T{};
  const T am = kKicked && kExternal ? load<T>(a.moment_ext + i) : T{};
  DofWork<T> on_x, on_y, on_theta;
  const T vx = advance_dof<M>(grain[slot_vx], m, fx, ax, held_dof<T>(held, hold_x), dt, on_x);
  const T vy = advance_dof<M>(grain[slot_vy], m, fy, ay, held_dof<T>(held, hold_y), dt, on_y);
  const T omega = advance_dof<M>(grain[slot_omega], load<T>(a.I + i), moment, am,
                                 held_dof<T>(held, hold_theta), dt, on_theta);
  grain[slot_vx] = vx;
  grain[slot_vy] = vy;
  grain[slot_omega] = omega;
  grain[slot_x] = grain[slot_x] + dt * vx;
  grain[slot_y] = grain[slot_y] + dt * vy;
  grain[slot_theta] = grain[slot_theta] + dt * omega;
  store_records(a.records, i, grain);
  if constexpr (std::is_same_v<T, double>) {
    staged[0][at] = grain[slot_x];
    staged[1][at] = grain[slot_y];
    staged[2][at] = grain[slot_r];
  } else {
    store_vector(staged[0] + at, grain[slot_x]);
    store_vector(staged[1] + at, grain[slot_y]);
    store_vector(staged[2] + at, grain[slot_r]);
  }
  add_terms<kWidth>(work.kinetic_mean, l, on_x.kinetic_mean, on_y.kinetic_mean,
                    on_theta.kinetic_mean);
  add_terms<kWidth>(work.external, l, on_x.external, on_y.external, on_theta.external);
  add_terms<kWidth>(work.boundary, l, on_x.boundary, on_y.boundary, on_theta.boundary);
}

// Grains [begin, end): whole groups of kLanes as vectors of kWidth, then the rest one by one
// into the same lanes, in blocks of kAfterAdvanceBlock handed to `after` (on thread `thread`) as
// they are done. (Not a lambda: a lambda's body is not built with its caller's instruction
// set.) It reads up to 7 streams at once (the records, I, held, the load records and the three
// external loads), within what this host's prefetchers follow (~14, rolldem-stream), and
// asks for no lines ahead (with the fields as arrays, 15 streams, a large chunk did:
// docs/benchmarks.md, sessions 9 and 24).
template <Integrator M, int kWidth, bool kKicked, bool kExternal>
[[gnu::always_inline]] inline void advance_range(const StepArrays& a, std::size_t begin,
                                                 std::size_t end, Vec2 body, double dt,
                                                 LaneWork<kWidth>& work, AfterAdvance after,
                                                 int thread) {
  static_assert(kAfterAdvanceBlock % kLanes == 0);
  alignas(64) Staged staged;
  std::size_t i = begin;
  while (i < end) {
    const std::size_t first = i, block_end = std::min(end, first + kAfterAdvanceBlock);
    for (; i + kLanes <= block_end; i += kLanes)
#pragma GCC unroll 4
      for (std::size_t l = 0; l < kLanes; l += kWidth)
        advance_grains<M, kWidth, kKicked, kExternal, FieldVector<kWidth>>(
            a, i + l, l, body, dt, work, staged, i + l - first);
    // Only the range's last block ends in grains one by one, from a lane 0.
    for (std::size_t l = 0; i < block_end; ++i, ++l)
      advance_grains<M, kWidth, kKicked, kExternal, double>(a, i, l, body, dt, work, staged,
                                                            i - first);
    if (after.run)
      after.run(after.context, thread, first, block_end - first, staged[0], staged[1], staged[2]);
  }
}

// The range built for each kind of load: none; the contacts' and the body force; those and the
// external loads.
template <Integrator M, int kWidth>
[[gnu::always_inline]] inline StepWork advance_chunk(const StepArrays& a, bool kicked,
                                                     std::size_t begin, std::size_t end, Vec2 body,
                                                     double dt, AfterAdvance after, int thread) {
  LaneWork<kWidth> work;
  if (!kicked)
    advance_range<M, kWidth, false, false>(a, begin, end, body, dt, work, after, thread);
  else if (a.fx_ext)
    advance_range<M, kWidth, true, true>(a, begin, end, body, dt, work, after, thread);
  else
    advance_range<M, kWidth, true, false>(a, begin, end, body, dt, work, after, thread);
  return {sum_lanes<kWidth>(work.kinetic_mean), sum_lanes<kWidth>(work.external),
          sum_lanes<kWidth>(work.boundary)};
}

// One build of advance_chunk per instruction set; the bodies are the same source.
using ChunkFn = StepWork (*)(const StepArrays&, bool, std::size_t, std::size_t, Vec2, double,
                             AfterAdvance, int);

template <Integrator M>
StepWork chunk_baseline(const StepArrays& a, bool kicked, std::size_t begin, std::size_t end,
                        Vec2 body, double dt, AfterAdvance after, int thread) {
  return advance_chunk<M, 2>(a, kicked, begin, end, body, dt, after, thread);
}

template <Integrator M>
ROLLDEM_BUILD_AVX2 StepWork chunk_avx2(const StepArrays& a, bool kicked, std::size_t begin,
                                       std::size_t end, Vec2 body, double dt, AfterAdvance after,
                                       int thread) {
  return advance_chunk<M, 4>(a, kicked, begin, end, body, dt, after, thread);
}
template <Integrator M>
ROLLDEM_BUILD_AVX512 StepWork chunk_avx512(const StepArrays& a, bool kicked, std::size_t begin,
                                           std::size_t end, Vec2 body, double dt,
                                           AfterAdvance after, int thread) {
  return advance_chunk<M, 8>(a, kicked, begin, end, body, dt, after, thread);
}

// First grain of work chunk k of n grains (k = kWorkChunks: n): a multiple of kLanes, so that
// only the last chunk ends in grains taken one by one. With the cuts at n k / kWorkChunks every
// chunk of the dense panel (77 grains) had five, 7% of the grains at several times a lane's
// cost.
std::size_t work_chunk_begin(int k, std::size_t n) {
  if (k >= kWorkChunks) return n;
  return n * static_cast<std::size_t>(k) / kWorkChunks / kLanes * kLanes;
}

// The first work chunk thread t of `threads` advances (t = threads: kWorkChunks).
int first_chunk_advanced(const ThreadBalance* balance, int threads, int t) {
  return static_cast<int>(cut_begin(balance, threads, t, kWorkChunks));
}

// An external load array for StepArrays: null when no grain has one.
const double* external(const AlignedVector<double>& loads) {
  return loads.empty() ? nullptr : loads.data();
}

template <Integrator M>
StepWork integrate(Grains& g, const KickLoads& kick, double dt, int threads, SimdLevel simd,
                   const ThreadBalance* balance, BeforeAdvance before, AfterAdvance after) {
  // The build for `simd` (scalar: the baseline build; the leapfrog has no separate scalar path).
  const ChunkFn advance =
      build_for<ChunkFn>(simd, chunk_baseline<M>, chunk_avx2<M>, chunk_avx512<M>);
  const std::size_t n = g.size();
  const bool kicked = kick.contact_loads != nullptr;
  const Vec2 body = kicked ? kick.body_acceleration : Vec2{};
  const StepArrays arrays{
      g.records.data(),       g.I.data(),         external(g.fx_ext), external(g.fy_ext),
      external(g.moment_ext), kick.contact_loads, g.held.data()};
  StepWork chunk_work[kWorkChunks];
  const int blocks = std::clamp(threads, 1, ThreadBalance::kMaxThreads);
  // Thread t's chunks: [first_chunk(t), first_chunk(t + 1)).
  const auto first_chunk = [&](int t) { return first_chunk_advanced(balance, blocks, t); };
  ThreadTeam::local().run(blocks, [&](int t) {
    // The chunks' sums in this thread's stack first, copied out at its end: the caller reads
    // chunk_work from its core after the run, so a worker storing to it chunk by chunk fetched
    // a line back from there at each store, holding up its later stores (as the force pass's
    // run sums, force_pass.cpp).
    StepWork mine[kWorkChunks];
    const int first = first_chunk(t), end = first_chunk(t + 1);
    if (before.run) before.run(before.context, work_chunk_begin(first, n), work_chunk_begin(end, n));
    for (int k = first; k < end; ++k)
      mine[k] = advance(arrays, kicked, work_chunk_begin(k, n), work_chunk_begin(k + 1, n), body,
                        dt, after, t);
    std::copy(mine + first, mine + end, chunk_work + first);
  });
  StepWork total;
  for (const StepWork& w : chunk_work) {
    total.kinetic_mean += w.kinetic_mean;
    total.external += w.external;
    total.boundary += w.boundary;
  }
  return total;
}

}  // namespace

StepWork integrate_step(Integrator method, Grains& grains, const KickLoads& kick, double dt,
                        int threads, SimdLevel simd, const ThreadBalance* balance,
                        BeforeAdvance before, AfterAdvance after) {
  grains.check_external_loads();
  switch (method) {
    case Integrator::velocity_verlet:
      return integrate<Integrator::velocity_verlet>(grains, kick, dt, threads, simd, balance,
                                                    before, after);
    case Integrator::euler:
      return integrate<Integrator::euler>(grains, kick, dt, threads, simd, balance, before, after);
    case Integrator::leapfrog: break;
  }
  return integrate<Integrator::leapfrog>(grains, kick, dt, threads, simd, balance, before, after);
}

std::size_t first_grain_advanced(const ThreadBalance* balance, int threads, int t,
                                 std::size_t n) {
  return work_chunk_begin(first_chunk_advanced(balance, threads, t), n);
}

StepWork leapfrog_step(Grains& g, Vec2 body_acceleration, double dt, int threads) {
  return integrate_step(Integrator::leapfrog, g, {g.load_records.data(), body_acceleration}, dt,
                        threads);
}

}  // namespace rolldem
