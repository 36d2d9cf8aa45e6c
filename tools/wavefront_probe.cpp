// rolldem-wavefront: a probe of temporal blocking for the scale target of issue 6 (the cost per
// particle-step flat from 1e3 to 1e6 grains). One step of the engine streams every grain and
// contact once: beyond the caches (the 1e5 and 1e6 panels) each step brings them all from memory
// again. A sweep of S steps over the grains in a wavefront uses each segment S times while it is
// in the cache: step s of a segment of contacts runs as soon as step s - 1 has advanced every
// grain that segment touches, so the S steps trail each other by about one reach of the pairs
// (B - A, a column of the panel) and a window of some S columns lives in the caches.
//
// The probe runs the dense hexagonal panel of rolldem-bench (perimeter held, every contact
// closed) with a step of its own made of the engine's pieces: the force pass's SIMD kernel
// (ContactKernel, the same lanes and bits), the loads added onto A and B in store order, and a
// leapfrog that clears each grain's loads once it has used them; no broad phase (the panel keeps
// its pairs) and no energy sums. Its schedules take turns on one state, round by round, with the
// engine's own step (Simulation::step, the reference the probe's step should be near):
//  - separate passes: all the contacts, then all the grains (the engine's order);
//  - leapfrog fused: each segment's completed grains advanced right behind it, one step a sweep;
//  - S = 2, 4, 8 steps a sweep (the wavefront);
//  - the separate passes, and 8 steps a sweep, with the engine's box test (mark_grains_outside)
//    after each advance: what the engine's step adds to a step beyond the caches;
//  - the traffic alone (the separate passes with and without the box test, and 8 steps a sweep):
//    every load and store of those schedules, with their prefetch, and none of their arithmetic,
//    the state left as it was: what the memory adds to the step's loads and stores by themselves.
// A grain's loads are summed in the store's order in every schedule, so the state's bits do not
// depend on it: checked first (16 steps of each from one state, every piece checked against the
// rules by ScheduleCheck, then a digest; the traffic alone must leave the digest of the state it
// started from, its loads cleared), and the probe exits 1 if any differs.
//
//   rolldem-wavefront [--columns C --rows R] [--steps N] [--repeats K] [--segment CONTACTS]
//
// It is a measurement, not the engine: the engine would also need its broad phase's box test and
// rebuilds, walls, plates, footings, energy ledger and threads inside the wavefront
// (docs/benchmarks.md, session 19, says what each one asks of it).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include "bench_panel.h"
#include "bit_digest.h"
#include "broad_phase.h"
#include "contact_batch.h"
#include "contact_flags.h"
#include "contact_prefetch.h"
#include "force_pass.h"
#include "simd_level.h"

using namespace rolldem;

namespace {

struct ProbeState {
  Grains grains;
  ContactStore store;
};

// A digest of the grains' positions, velocities and loads and of the histories: equal digests,
// equal bits.
std::uint64_t digest(const ProbeState& s) {
  BitDigest d;
  const Grains& g = s.grains;
  for (const auto* v : {&g.x, &g.y, &g.theta, &g.vx, &g.vy, &g.omega, &g.fx, &g.fy, &g.moment})
    d.add_all(*v);
  const ContactHistories& c = s.store.history;
  for (const auto* v : {&c.f_s, &c.f_r, &c.m_s, &c.u_n_prev}) d.add_all(*v);
  return d.value();
}

// What ProbeStep::grains() reads and writes, without the leapfrog (ProbeStep::set_traffic_only):
// each grain's mass, inertia, held bits and loads read and the loads cleared (+0: a sum from +0 is
// never -0), its positions and velocities written back times `one` (1, exact). `zero` is 0; the
// compiler sees neither. Built for each instruction set (simd_level.h), as the engine's leapfrog.
[[gnu::always_inline]] inline void replay_grain_range(Grains& g, std::size_t i0, std::size_t i1,
                                                      double one, double zero) {
  double* __restrict fx = g.fx.data();
  double* __restrict fy = g.fy.data();
  double* __restrict moment = g.moment.data();
  double* __restrict x = g.x.data();
  double* __restrict y = g.y.data();
  double* __restrict theta = g.theta.data();
  double* __restrict vx = g.vx.data();
  double* __restrict vy = g.vy.data();
  double* __restrict omega = g.omega.data();
  const double* __restrict m = g.m.data();
  const double* __restrict inertia = g.I.data();
  const std::uint8_t* __restrict held = g.held.data();
  for (std::size_t i = i0; i < i1; ++i) {
    const double cleared =
        (m[i] + inertia[i] + fx[i] + fy[i] + moment[i] + double(held[i])) * zero + 0.0;
    vx[i] *= one;
    vy[i] *= one;
    omega[i] *= one;
    x[i] *= one;
    y[i] *= one;
    theta[i] *= one;
    fx[i] = fy[i] = moment[i] = cleared;
  }
}
using ReplayGrainsFn = void (*)(Grains&, std::size_t, std::size_t, double, double);
void replay_grains_baseline(Grains& g, std::size_t i0, std::size_t i1, double one, double zero) {
  replay_grain_range(g, i0, i1, one, zero);
}
ROLLDEM_BUILD_AVX2 void replay_grains_avx2(Grains& g, std::size_t i0, std::size_t i1, double one,
                                           double zero) {
  replay_grain_range(g, i0, i1, one, zero);
}
ROLLDEM_BUILD_AVX512 void replay_grains_avx512(Grains& g, std::size_t i0, std::size_t i1,
                                               double one, double zero) {
  replay_grain_range(g, i0, i1, one, zero);
}

// The probe's step, in pieces: a range of contacts (whole batches but the last) and a range of
// grains. Same bits whichever pieces a step is cut into, as long as each step's contacts and
// grains are taken in order.
class ProbeStep {
 public:
  ProbeStep(ProbeState& s, const ContactParams& p, double dt)
      : s_(s), kernel_(p, mechanisms_used(p), dt, SimdLevel::best), dt_(dt),
        prefetch_(s.store.size() >= kPrefetchFrom), one_(kOpaqueOne), zero_(one_ - one_),
        replay_grains_(build_for<ReplayGrainsFn>(SimdLevel::best, replay_grains_baseline,
                                                 replay_grains_avx2, replay_grains_avx512)) {}

  // The traffic alone: contacts() and grains() then make every load and store of the step, in
  // its order and with its prefetch, and none of its arithmetic (replay_contacts,
  // replay_grain_range); the state's bits stay as they were, the loads cleared. In the caches
  // that is what the step's loads and stores cost by themselves; beyond them, the difference is
  // what the memory adds to them.
  void set_traffic_only(bool on) { traffic_only_ = on; }

  // Contacts [c0, c1): the kernel, then each fast lane's loads onto its grains in order.
  // Returns false if a lane needed the scalar law (sliding, or a contact the probe does not
  // cover).
  // `from_memory`: the step is the first of its sweep, so its contacts and grains come from
  // memory, and a large store's lines are asked for ahead; later steps find them in the caches,
  // where the requests only cost.
  bool contacts(std::size_t c0, std::size_t c1, bool from_memory) {
    if (traffic_only_) return replay_contacts(c0, c1, from_memory);
    Grains& g = s_.grains;
    ContactStore& store = s_.store;
    const PairKey* const keys = store.keys.data();
    double* const fx = g.fx.data();
    double* const fy = g.fy.data();
    double* const moment = g.moment.data();
    const std::size_t n_store = store.size();
    for (std::size_t batch = c0; batch < c1; batch += ContactBatch::kLanes) {
      const std::size_t n = std::min(ContactBatch::kLanes, c1 - batch);
      if (prefetch_ && from_memory) {  // as the force pass asks on a large store
        if (batch + kPrefetchAhead + ContactBatch::kLanes <= n_store)
          prefetch_contacts(keys, store.history, batch + kPrefetchAhead);
        if (batch + kPrefetchGrainsAhead < n_store)
          prefetch_grains(g, fx, fy, moment, keys[batch + kPrefetchGrainsAhead]);
      }
      // Without the sliding branches, as the engine runs a batch where nothing slid lately
      // (ForcePassWorkspace::sliding_guess: every batch of the dense panel): a lane that slides
      // comes back for the scalar law, which the probe does not cover.
      kernel_(batch_input(store, batch, g), n, lanes_, /*sliding=*/false);
      for (std::size_t l = 0; l < n; ++l) {
        if (lanes_.status[l] == ContactBatch::apart) continue;
        if (lanes_.status[l] != ContactBatch::fast) return false;
        const PairKey key = keys[batch + l];
        fx[key.a] += lanes_.fa_x[l];
        fy[key.a] += lanes_.fa_y[l];
        moment[key.a] += lanes_.moment_a[l];
        fx[key.b] += lanes_.fb_x[l];
        fy[key.b] += lanes_.fb_y[l];
        moment[key.b] += lanes_.moment_b[l];
      }
    }
    return true;
  }

  // With `boxes` (the broad phase's boxes as inserted, Box2D units `scale` per metre), grains()
  // also runs the engine's box test (mark_grains_outside, as the next step's update would) on the
  // grains it advanced; nullptr: none.
  void set_box_test(const std::vector<b2AABB>* boxes, double scale) {
    boxes_ = boxes;
    scale_ = scale;
    outside_.resize(s_.grains.size());
  }

  // Grains [i0, i1): the leapfrog (held degrees keep their velocity), then the loads cleared for
  // the next step's contacts, then the box test if set. Returns false if a grain left its box
  // (the pairs would be rebuilt, which the probe does not do).
  bool grains(std::size_t i0, std::size_t i1) {
    Grains& g = s_.grains;
    const double dt = dt_;
    if (traffic_only_) {
      replay_grains_(g, i0, i1, one_, zero_);
    } else {
      for (std::size_t i = i0; i < i1; ++i) {
        const std::uint8_t held = g.held[i];
        if (!(held & hold_x)) g.vx[i] += dt * g.fx[i] / g.m[i];
        if (!(held & hold_y)) g.vy[i] += dt * g.fy[i] / g.m[i];
        if (!(held & hold_theta)) g.omega[i] += dt * g.moment[i] / g.I[i];
        g.x[i] += dt * g.vx[i];
        g.y[i] += dt * g.vy[i];
        g.theta[i] += dt * g.omega[i];
        g.fx[i] = g.fy[i] = g.moment[i] = 0.0;
      }
    }
    if (!boxes_) return true;
    mark_grains_outside(SimdLevel::best, g, *boxes_, scale_, i0, i1, outside_.data() + i0);
    return std::none_of(outside_.begin() + i0, outside_.begin() + i1,
                        [](std::uint8_t out) { return out != 0; });
  }

 private:
  // What contacts() reads and writes, without the law: each contact's key, A's and B's six
  // fields, its four histories and A's and B's loads. The values read are folded into a product
  // with zero_ (0, which the compiler cannot see), added to the loads (x + -0 or +0 is x, and a
  // sum of loads from +0 is never -0); each history is written back times one_ (exact). So the
  // state's bits stay as they were. Returns false on a wall's contact (the panel has none).
  bool replay_contacts(std::size_t c0, std::size_t c1, bool from_memory) {
    Grains& g = s_.grains;
    ContactStore& store = s_.store;
    ContactHistories& h = store.history;
    const PairKey* const keys = store.keys.data();
    double* const fx = g.fx.data();
    double* const fy = g.fy.data();
    double* const moment = g.moment.data();
    const double* const x = g.x.data();
    const double* const y = g.y.data();
    const double* const vx = g.vx.data();
    const double* const vy = g.vy.data();
    const double* const omega = g.omega.data();
    const double* const r = g.r.data();
    const std::size_t n_store = store.size();
    for (std::size_t batch = c0; batch < c1; batch += ContactBatch::kLanes) {
      const std::size_t n = std::min(ContactBatch::kLanes, c1 - batch);
      if (prefetch_ && from_memory) {  // as contacts() asks
        if (batch + kPrefetchAhead + ContactBatch::kLanes <= n_store)
          prefetch_contacts(keys, h, batch + kPrefetchAhead);
        if (batch + kPrefetchGrainsAhead < n_store)
          prefetch_grains(g, fx, fy, moment, keys[batch + kPrefetchGrainsAhead]);
      }
      for (std::size_t c = batch; c < batch + n; ++c) {
        const PairKey key = keys[c];
        if (key.is_wall()) return false;
        const std::uint32_t a = key.a, b = key.b;
        const double nothing = ((x[a] + y[a] + vx[a] + vy[a] + omega[a] + r[a]) +
                                (x[b] + y[b] + vx[b] + vy[b] + omega[b] + r[b])) *
                               zero_;
        h.f_s[c] *= one_;
        h.f_r[c] *= one_;
        h.m_s[c] *= one_;
        h.u_n_prev[c] *= one_;
        fx[a] += nothing;
        fy[a] += nothing;
        moment[a] += nothing;
        fx[b] += nothing;
        fy[b] += nothing;
        moment[b] += nothing;
      }
    }
    return true;
  }

  // 1, read at run time: no compiler folds x * one_ or x * zero_ away.
  static inline volatile double kOpaqueOne = 1.0;

  ProbeState& s_;
  ContactKernel kernel_;
  ContactBatch lanes_;
  double dt_;
  bool prefetch_;
  double one_, zero_;
  ReplayGrainsFn replay_grains_;
  bool traffic_only_ = false;
  const std::vector<b2AABB>* boxes_ = nullptr;
  double scale_ = 0.0;
  std::vector<std::uint8_t> outside_;
};

// The segments of a sweep: segment j is contacts [first[j], first[j + 1]); once a step has run
// segments 0 .. j, the grains below complete[j] have all their contacts behind it (the store is
// sorted by A and B > A), and it has touched no grain at or above touched[j].
struct Segments {
  std::vector<std::size_t> first, complete, touched;
};

Segments cut_segments(const ContactStore& store, std::size_t n_grains, std::size_t per_segment) {
  Segments seg;
  const std::size_t n = store.size();
  std::size_t reach = 0;
  for (std::size_t c0 = 0; c0 < n; c0 += per_segment) {
    const std::size_t c1 = std::min(n, c0 + per_segment);
    for (std::size_t c = c0; c < c1; ++c)
      if (!store.keys[c].is_wall()) reach = std::max<std::size_t>(reach, store.keys[c].b + 1);
    seg.first.push_back(c0);
    seg.complete.push_back(c1 < n ? store.keys[c1].a : n_grains);
    seg.touched.push_back(reach);
  }
  seg.first.push_back(n);
  return seg;
}

// What a schedule must respect, checked contact by contact and grain by grain (for the probe's
// own test, not timed): step s of a sweep reads and loads only grains advanced s times in it, and
// advances a grain only once its every contact of step s is behind it. Throws std::logic_error
// naming the first breach.
class ScheduleCheck {
 public:
  explicit ScheduleCheck(const ContactStore& store, std::size_t n_grains)
      : keys_(store.keys), contacts_of_(n_grains), steps_(n_grains), behind_(n_grains) {
    for (const PairKey& key : keys_) {
      ++contacts_of_[key.a];
      if (!key.is_wall()) ++contacts_of_[key.b];
    }
  }
  void start_sweep() {
    std::fill(steps_.begin(), steps_.end(), 0);
    std::fill(behind_.begin(), behind_.end(), 0);
  }
  void contacts(std::size_t c0, std::size_t c1, int step) {
    for (std::size_t c = c0; c < c1; ++c) {
      const PairKey key = keys_[c];
      reads(key.a, step, c);
      if (!key.is_wall()) reads(key.b, step, c);
    }
  }
  void grains(std::size_t i0, std::size_t i1, int step) {
    for (std::size_t i = i0; i < i1; ++i) {
      if (steps_[i] != step || behind_[i] != contacts_of_[i])
        throw std::logic_error("step " + std::to_string(step) + " advances grain " +
                               std::to_string(i) + " with " + std::to_string(behind_[i]) + " of its " +
                               std::to_string(contacts_of_[i]) + " contacts behind it, advanced " +
                               std::to_string(steps_[i]) + " times");
      ++steps_[i];
      behind_[i] = 0;
    }
  }

 private:
  void reads(std::uint32_t grain, int step, std::size_t c) {
    if (steps_[grain] != step)
      throw std::logic_error("step " + std::to_string(step) + " runs contact " + std::to_string(c) +
                             " on grain " + std::to_string(grain) + ", advanced " +
                             std::to_string(steps_[grain]) + " times");
    ++behind_[grain];
  }
  const PairList& keys_;
  std::vector<int> contacts_of_, steps_, behind_;
};

// `sweeps` sweeps of `depth` steps each. Step s of a sweep may run its next segment once step
// s - 1 has advanced every grain that segment touches; it then advances the grains that segment
// completed. The first step runs one segment at a time, and after each every later step as many
// as it may, so that each trails the one before as closely as the pairs allow (the smallest
// window of grains in the caches). Returns false as ProbeStep::contacts and grains do. With `check`, each
// piece is checked before it runs.
bool run_sweeps(ProbeStep& step, const Segments& seg, int depth, int sweeps,
                ScheduleCheck* check = nullptr) {
  const std::size_t n_seg = seg.first.size() - 1;
  std::vector<std::size_t> next(depth), advanced(depth);
  for (int sweep = 0; sweep < sweeps; ++sweep) {
    std::fill(next.begin(), next.end(), 0);
    std::fill(advanced.begin(), advanced.end(), 0);
    if (check) check->start_sweep();
    while (next[depth - 1] < n_seg) {
      for (int s = 0; s < depth; ++s) {
        for (std::size_t& j = next[s]; j < n_seg; ++j) {
          if (s > 0 && advanced[s - 1] < seg.touched[j]) break;
          if (check) check->contacts(seg.first[j], seg.first[j + 1], s);
          if (!step.contacts(seg.first[j], seg.first[j + 1], s == 0)) return false;
          if (check) check->grains(advanced[s], seg.complete[j], s);
          if (!step.grains(advanced[s], seg.complete[j])) return false;
          advanced[s] = seg.complete[j];
          if (s == 0) {
            ++j;
            break;
          }
        }
      }
    }
  }
  return true;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rolldem-wavefront: several steps a sweep over the grains (temporal blocking), "
               "measured on the dense hexagonal panel",
               "rolldem-wavefront"};
  int columns = 1414, rows = 708, steps = 64, repeats = 5;
  std::size_t per_segment = 4096;
  app.add_option("--columns", columns, "lattice columns")->check(CLI::Range(2, 1 << 20))->capture_default_str();
  app.add_option("--rows", rows, "grains in a long column")->check(CLI::Range(2, 1 << 20))->capture_default_str();
  app.add_option("--steps", steps, "steps per repeat and schedule, a multiple of 8")
      ->check(CLI::Range(8, 1 << 24))
      ->check([](const std::string& v) {
        return std::stol(v) % 8 == 0 ? std::string() : std::string("not a multiple of 8");
      })
      ->capture_default_str();
  app.add_option("--repeats", repeats, "rounds of the schedules (medians reported)")->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--segment", per_segment, "contacts a segment of the wavefront, a multiple of 16")
      ->check(CLI::Range(16, 1 << 30))
      ->check([](const std::string& v) {
        return std::stol(v) % 16 == 0 ? std::string() : std::string("not a multiple of 16");
      })
      ->capture_default_str();
  if (const ParseOutcome parsed = parse_command_line(app, argc, argv); !parsed.go_on())
    return report(parsed);

  Simulation sim(kBenchSkin);
  const std::size_t n = add_bench_panel(sim, columns, rows, RollingCase::C);
  sim.dt = 5.8774956710469827e-07;  // rolldem-bench's --dt in tools/bench_scale.sh
  sim.run(16);                      // the pairs built, the contacts closed
  ProbeState start{sim.grains, sim.contacts()};

  // The schedules: the engine's own step; the probe's step as the engine orders it (all the
  // contacts, then all the grains: one segment); each segment's grains advanced right behind it
  // (the leapfrog fused, 1 step a sweep); the wavefront, 2, 4 and 8 steps a sweep; and the
  // separate passes and 8 steps a sweep with the engine's box test after each advance (in
  // separate passes, a third pass over the grains, as the engine runs it at the next step's
  // start; in the sweep, on the grains just advanced).
  struct Schedule {
    const char* name;
    int depth;  // steps a sweep; 0: the engine
    const Segments* segments;
    bool box_test;
    bool traffic_only = false;  // ProbeStep::set_traffic_only
  };
  const Segments seg = cut_segments(start.store, n, per_segment);
  const Segments whole = cut_segments(start.store, n, start.store.size() + 16);
  const std::vector<Schedule> schedules{{"engine's step", 0, nullptr, false},
                                        {"probe, separate passes", 1, &whole, false},
                                        {"probe, leapfrog fused", 1, &seg, false},
                                        {"probe, 2 steps a sweep", 2, &seg, false},
                                        {"probe, 4 steps a sweep", 4, &seg, false},
                                        {"probe, 8 steps a sweep", 8, &seg, false},
                                        {"separate, box test", 1, &whole, true},
                                        {"8 a sweep, box test", 8, &seg, true},
                                        {"traffic only, separate", 1, &whole, false, true},
                                        {"traffic, separate, box", 1, &whole, true, true},
                                        {"traffic only, 8 a sweep", 8, &seg, false, true}};
  const std::vector<b2AABB> boxes = sim.broad_phase().state().grain_boxes;
  const double scale = sim.broad_phase().scale();
  const auto run_schedule = [&](ProbeStep& step, const Schedule& schedule, int steps,
                                ScheduleCheck* check) {
    step.set_box_test(schedule.box_test ? &boxes : nullptr, scale);
    step.set_traffic_only(schedule.traffic_only);
    return run_sweeps(step, *schedule.segments, schedule.depth, steps / schedule.depth, check);
  };
  const auto not_covered = [] {
    std::fprintf(stderr, "rolldem-wavefront: a contact needs the scalar law, or a grain left its "
                         "box (the probe covers the closed dense panel, nothing sliding, at rest "
                         "in its pairs, only)\n");
    return 1;
  };

  // Every schedule of the probe, 16 steps from the same state, each piece checked: the same bits
  // (the traffic alone: the state as it was, its loads cleared).
  std::uint64_t first_digest = 0;
  ProbeState at_rest = start;
  for (auto* loads : {&at_rest.grains.fx, &at_rest.grains.fy, &at_rest.grains.moment})
    std::fill(loads->begin(), loads->end(), 0.0);
  const std::uint64_t at_rest_digest = digest(at_rest);
  ScheduleCheck check(start.store, n);
  for (std::size_t v = 1; v < schedules.size(); ++v) {
    ProbeState s = start;
    ProbeStep step(s, sim.grain_contact, sim.dt);
    try {
      if (!run_schedule(step, schedules[v], 16, &check)) return not_covered();
    } catch (const std::logic_error& breach) {
      std::fprintf(stderr, "rolldem-wavefront: %s: %s\n", schedules[v].name, breach.what());
      return 1;
    }
    const std::uint64_t d = digest(s);
    std::printf("16 steps, %s: digest %016llx\n", schedules[v].name,
                static_cast<unsigned long long>(d));
    if (v == 1) first_digest = d;
    if (d != (schedules[v].traffic_only ? at_rest_digest : first_digest)) {
      std::fprintf(
          stderr, "rolldem-wavefront: the bits of \"%s\" differ from %s\n", schedules[v].name,
          schedules[v].traffic_only ? "the state it started from" : "the separate passes'");
      return 1;
    }
  }

  // Timed, taking turns repeat by repeat on one state.
  std::vector<std::vector<double>> ns(schedules.size());
  ProbeState s = start;
  ProbeStep step(s, sim.grain_contact, sim.dt);
  for (int r = 0; r < repeats; ++r)
    for (std::size_t v = 0; v < schedules.size(); ++v) {
      const int depth = schedules[v].depth;
      const auto t0 = std::chrono::steady_clock::now();
      if (depth == 0) sim.run(steps);
      else if (!run_schedule(step, schedules[v], steps, nullptr))
        return not_covered();
      ns[v].push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0)
                          .count() / (double(steps) * double(n)));
    }
  std::size_t max_reach = 0;
  for (std::size_t c = 0; c < start.store.size(); ++c)
    max_reach = std::max<std::size_t>(max_reach, start.store.keys[c].b - start.store.keys[c].a);
  std::printf("grains %zu, candidate pairs %zu, reach (B - A) up to %zu grains, segments of %zu "
              "contacts, %d x %d steps\n",
              n, start.store.size(), max_reach, per_segment, repeats, steps);
  for (std::size_t v = 0; v < schedules.size(); ++v) {
    std::vector<double> ratio;  // each repeat's rate over the separate passes' in its round
    for (int r = 0; r < repeats; ++r) ratio.push_back(ns[1][r] / ns[v][r]);
    std::printf("  %-24s median %.2f ns/particle-step (%.2f-%.2f), rate %.3f x the separate "
                "passes' (median of the rounds' ratios)\n",
                schedules[v].name, median(ns[v]), *std::min_element(ns[v].begin(), ns[v].end()),
                *std::max_element(ns[v].begin(), ns[v].end()), median(ratio));
  }
  return 0;
}
