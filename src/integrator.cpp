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

// Eight grains at a time in GCC's vector extension: one AVX-512 register in the x86-64-v4 build,
// two AVX2 ones in the x86-64-v3 build, four SSE2 ones in the baseline build (simd_level.h).
// Each lane does the scalar code's operations in the same order (IEEE, and -ffp-contract=off
// fuses none), so every build gives the same bits. A value of these types must not cross a call
// that is not inlined: the builds pass 64-byte vectors differently (in a zmm register, or in
// memory), so every function below that takes or returns one is always_inline, at every
// optimization level (this is GCC's -Wpsabi note, silenced for this file in CMakeLists.txt).
constexpr std::size_t kLanes = 8;
typedef double Lanes __attribute__((vector_size(8 * kLanes)));
typedef std::int64_t LaneMask __attribute__((vector_size(8 * kLanes)));
typedef std::uint8_t LaneBytes __attribute__((vector_size(kLanes)));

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
  const T v_new = held ? v_old : v_free;
  const T v_whole_step = held ? v_old : v_whole_free;
  const T mean_displacement = 0.5 * (v_old + v_new) * dt;
  work.external = applied_load * mean_displacement;
  // The support supplies whatever keeps the prescribed velocity: m dv/dt - (all loads), where
  // dv = 0 exactly.
  const T support = (0.0 - contact_load) - applied_load;
  work.boundary = held ? support * mean_displacement : T{};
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
  const double *I, *fx_ext, *fy_ext, *moment_ext;          // the external loads null when none
  const double *contact_fx, *contact_fy, *contact_moment;  // null when not kicked
  const std::uint8_t* held;
};

// A chunk's work sums, a lane each: grain begin + kLanes q + l adds to lane l, grain after grain;
// the lanes are then added by tree_sum8.
struct LaneWork {
  Lanes kinetic_mean{}, external{}, boundary{};
};

static_assert(kLanes == 8, "the lanes are added by tree_sum8");

// Reads (T double) one value at `p`, or (Lanes) kLanes consecutive ones.
template <class T>
[[gnu::always_inline]] inline T load(const double* p) {
  T v;
  std::memcpy(&v, p, sizeof v);
  return v;
}
template <class T>
[[gnu::always_inline]] inline void store(double* p, T v) {
  std::memcpy(p, &v, sizeof v);
}

// The records of grain i (T double) or of grains i .. i + kLanes - 1 (T Lanes: eight records
// loaded whole and transposed, grain_records.h; kWidth: in registers of that many doubles) as their
// eight fields, slot by slot; and back.
static_assert(kLanes == kGrainRecordDoubles);
template <int kWidth, class T>
[[gnu::always_inline]] inline void load_records(const double* records, std::size_t i,
                                                T (&fields)[kGrainRecordDoubles]) {
  if constexpr (std::is_same_v<T, Lanes>) {
    Lanes rows[kLanes];
    std::memcpy(rows, records + kGrainRecordDoubles * i, sizeof rows);
    transpose_records<kWidth>(rows, fields);
  } else {
    for (std::size_t k = 0; k < kGrainRecordDoubles; ++k)
      fields[k] = records[kGrainRecordDoubles * i + k];
  }
}
template <int kWidth, class T>
[[gnu::always_inline]] inline void store_records(double* records, std::size_t i,
                                                 const T (&fields)[kGrainRecordDoubles]) {
  if constexpr (std::is_same_v<T, Lanes>) {
    Lanes rows[kLanes];
    transpose_records<kWidth>(fields, rows);
    std::memcpy(records + kGrainRecordDoubles * i, rows, sizeof rows);
  } else {
    for (std::size_t k = 0; k < kGrainRecordDoubles; ++k)
      records[kGrainRecordDoubles * i + k] = fields[k];
  }
}

// Whether a grain's (Mask bool) or each lane's (Mask LaneMask) degree of freedom `dof` is held.
template <class Mask, class Held>
[[gnu::always_inline]] inline Mask held_dof(Held held, HeldDof dof) {
  return Mask((held & static_cast<std::int64_t>(dof)) != 0);
}

// Adds one grain's three terms to `sum`: as vectors (T Lanes) or into lane l (T double), x, then
// y, then theta.
template <class T>
[[gnu::always_inline]] inline void add_terms(Lanes& sum, std::size_t l, const T& x, const T& y,
                                             const T& theta) {
  if constexpr (std::is_same_v<T, Lanes>) {
    sum += x;
    sum += y;
    sum += theta;
  } else {
    sum[l] += x;
    sum[l] += y;
    sum[l] += theta;
  }
}

// Grain i (T double, lane l) or grains i .. i + kLanes - 1 (T Lanes): advanced, their work into
// `work`. Unkicked (kKicked false), no load acts; kicked without external loads (kExternal
// false), the applied load is the body force alone, from a zero in their place (0 + m g, the
// same bits as a stored zero).
// Their new x, y and their r are also written to `staged` (x, y, r: AfterAdvance's arrays) from
// element `at`.
using Staged = double[3][kAfterAdvanceBlock];
template <Integrator M, int kWidth, bool kKicked, bool kExternal, class T>
[[gnu::always_inline]] inline void advance_grains(const StepArrays& a, std::size_t i, std::size_t l,
                                                  Vec2 body, double dt, LaneWork& work,
                                                  Staged& staged, std::size_t at) {
  constexpr bool lanes = std::is_same_v<T, Lanes>;
  using Mask = std::conditional_t<lanes, LaneMask, bool>;
  using Held = std::conditional_t<lanes, LaneMask, std::uint8_t>;
  Held held;
  if constexpr (lanes) {
    LaneBytes bytes;
    std::memcpy(&bytes, a.held + i, sizeof bytes);
    held = __builtin_convertvector(bytes, LaneMask);
  } else {
    held = a.held[i];
  }
  T grain[kGrainRecordDoubles];
  load_records<kWidth>(a.records, i, grain);
  const T m = grain[slot_m];
  const T fx = kKicked ? load<T>(a.contact_fx + i) : T{};
  const T fy = kKicked ? load<T>(a.contact_fy + i) : T{};
  const T moment = kKicked ? load<T>(a.contact_moment + i) : T{};
  const T ax = kKicked ? (kExternal ? load<T>(a.fx_ext + i) : T{}) + m * body.x : T{};
  const T ay = kKicked ? (kExternal ? load<T>(a.fy_ext + i) : T{}) + m * body.y : T{};
  const T am = kKicked && kExternal ? load<T>(a.moment_ext + i) : T{};
  DofWork<T> on_x, on_y, on_theta;
  const T vx = advance_dof<M>(grain[slot_vx], m, fx, ax, held_dof<Mask>(held, hold_x), dt, on_x);
  const T vy = advance_dof<M>(grain[slot_vy], m, fy, ay, held_dof<Mask>(held, hold_y), dt, on_y);
  const T omega = advance_dof<M>(grain[slot_omega], load<T>(a.I + i), moment, am,
                                 held_dof<Mask>(held, hold_theta), dt, on_theta);
  grain[slot_vx] = vx;
  grain[slot_vy] = vy;
  grain[slot_omega] = omega;
  grain[slot_x] = grain[slot_x] + dt * vx;
  grain[slot_y] = grain[slot_y] + dt * vy;
  grain[slot_theta] = grain[slot_theta] + dt * omega;
  store_records<kWidth>(a.records, i, grain);
  store(staged[0] + at, grain[slot_x]);
  store(staged[1] + at, grain[slot_y]);
  store(staged[2] + at, grain[slot_r]);
  add_terms(work.kinetic_mean, l, on_x.kinetic_mean, on_y.kinetic_mean, on_theta.kinetic_mean);
  add_terms(work.external, l, on_x.external, on_y.external, on_theta.external);
  add_terms(work.boundary, l, on_x.boundary, on_y.boundary, on_theta.boundary);
}

// Grains [begin, end): whole groups of kLanes as vectors, then the rest one by one into the same
// lanes, in blocks of kAfterAdvanceBlock handed to `after` (on thread `thread`) as they are done.
// (Not a lambda: a lambda's body is not built with its caller's instruction set.) It reads up to
// 9 streams at once (the records, I, held, the three contact loads and the three external
// ones), within what this host's prefetchers follow (~14, rolldem-stream), and asks for no lines
// ahead (with the fields as arrays, 15 streams, a large chunk did: docs/benchmarks.md, sessions
// 9 and 24).
template <Integrator M, int kWidth, bool kKicked, bool kExternal>
[[gnu::always_inline]] inline void advance_range(const StepArrays& a, std::size_t begin,
                                                 std::size_t end, Vec2 body, double dt,
                                                 LaneWork& work, AfterAdvance after, int thread) {
  static_assert(kAfterAdvanceBlock % kLanes == 0);
  alignas(64) Staged staged;
  std::size_t i = begin;
  while (i < end) {
    const std::size_t first = i, block_end = std::min(end, first + kAfterAdvanceBlock);
    for (; i + kLanes <= block_end; i += kLanes)
      advance_grains<M, kWidth, kKicked, kExternal, Lanes>(a, i, 0, body, dt, work, staged,
                                                           i - first);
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
  LaneWork work;
  if (!kicked)
    advance_range<M, kWidth, false, false>(a, begin, end, body, dt, work, after, thread);
  else if (a.fx_ext)
    advance_range<M, kWidth, true, true>(a, begin, end, body, dt, work, after, thread);
  else
    advance_range<M, kWidth, true, false>(a, begin, end, body, dt, work, after, thread);
  return {tree_sum8(work.kinetic_mean), tree_sum8(work.external), tree_sum8(work.boundary)};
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
  const bool kicked = kick.contact_fx != nullptr;
  const Vec2 body = kicked ? kick.body_acceleration : Vec2{};
  const StepArrays arrays{
      g.records.data(),       g.I.data(),      external(g.fx_ext), external(g.fy_ext),
      external(g.moment_ext), kick.contact_fx, kick.contact_fy,    kick.contact_moment,
      g.held.data()};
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
  return integrate_step(Integrator::leapfrog, g,
                        {g.fx.data(), g.fy.data(), g.moment.data(), body_acceleration}, dt, threads);
}

}  // namespace rolldem
