// rolldem-wavefront: what several steps a sweep over the grains (temporal blocking, a wavefront)
// would buy the step as it is now, for the scale target of issue 6 (the cost per particle-step
// flat from 1e3 to 1e6 grains; docs/benchmarks.md, session 28; session 19 measured an earlier
// probe on the arrays of then). One step streams every grain and contact once; a sweep of S
// steps runs step t of a segment of contacts as soon as step t - 1 has advanced every grain the
// segment touches, so the S steps trail each other by about one reach of the pairs (B - A: a
// column of the panel) plus a segment, and a window of S such lags is used S times while it is in
// the caches.
//
// The probe steps rolldem-bench's dense hexagonal panel (perimeter held, every contact closed,
// rolling case C, dt 5.877e-7 s, past its first 20 steps) with a step made of the engine's
// pieces: the force pass's kernel on the grains' records (ContactKernel, without the sliding
// branches), the plain scatter onto the load records (load_scatter.h), and a leapfrog of its own
// (scalar) that clears the loads it used; no box test, no energy sums. Its schedules, and the
// engine's own step for reference, take turns on their states, repeat by repeat:
//  - separate passes: all the contacts, then all the grains (the engine's order);
//  - S steps a sweep, for each S of --steps-a-sweep.
// Each grain's loads are summed in the store's order in every schedule, so the bits do not
// depend on it: first, 24 steps of the separate passes and of 4 and of 8 steps a sweep from one
// state (its grains shaken, so that a grain read a step early or late changes them) must give the
// same digest, else the probe exits 1 (--check-only stops there: the ctest).
//
//   rolldem-wavefront [--columns C --rows R] [--blocks K] [--repeats N] [--segment CONTACTS]
//                     [--steps-a-sweep 4,6,8] [--check-only]
//
// A measurement, not the engine: inside a sweep the engine would also need its box test, the
// energy runs of each step kept apart, and an exact rule for the broad phase (docs/design.md).
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <vector>

#include "bench_panel.h"
#include "bit_digest.h"
#include "contact_batch.h"
#include "contact_flags.h"
#include "force_pass.h"
#include "load_scatter.h"
#include "simulation.h"

using namespace rolldem;

namespace {

constexpr std::size_t kBatch = ContactBatch::kLanes;
constexpr double kScaleDt = 5.8774956710469827e-07;  // s, tools/bench_lib.sh's scale_dt

// Thrown when a lane needs the scalar law, which the probe's step does not have.
struct LaneNotFast {};

class ProbeStep {
 public:
  // A copy of `sim`'s grains and contacts, cut into segments of `segment` contacts.
  ProbeStep(const Simulation& sim, std::size_t segment)
      : grains_(sim.grains),
        store_(sim.contacts()),
        dt_(sim.dt),
        kernel_(sim.grain_contact, mechanisms_used(sim.grain_contact), sim.dt, SimdLevel::best),
        scatter_(plain_scatter(SimdLevel::best, false)),
        segment_(segment) {
    const std::size_t contacts = store_.size();
    segments_ = (contacts + segment - 1) / segment;
    for (std::size_t s = 0; s <= segments_; ++s) {
      const std::size_t c = std::min(s * segment, contacts);
      first_a_.push_back(c < contacts ? store_.keys[c].a
                                      : static_cast<std::uint32_t>(grains_.size()));
    }
    for (std::size_t s = 0; s < segments_; ++s) {
      std::uint32_t reach = 0;
      for (std::size_t c = s * segment; c < std::min((s + 1) * segment, contacts); ++c)
        reach = std::max(reach, std::max(store_.keys[c].a, store_.keys[c].b) + 1);
      reach_.push_back(reach);
    }
    std::fill(grains_.load_records.begin(), grains_.load_records.end(), 0.0);
  }

  Grains& grains() { return grains_; }
  std::size_t contacts() const { return store_.size(); }

  void separate_passes(int steps) {
    for (int t = 0; t < steps; ++t) {
      HeldLoads held;
      for (std::size_t s = 0; s < segments_; ++s) segment_contacts(s, held);
      store_held(held);
      advance(0, grains_.size());
    }
  }

  // `sweeps` sweeps of `depth` steps each.
  void wavefront(int depth, int sweeps) {
    const auto d = static_cast<std::size_t>(depth);
    std::vector<std::size_t> next_segment(d), advanced(d);  // of each step of the sweep
    std::vector<HeldLoads> held(d);
    // Step t may take its next segment once step t - 1 has advanced every grain it touches.
    const auto ready = [&](std::size_t t) {
      return next_segment[t] < segments_ && (t == 0 || advanced[t - 1] >= reach_[next_segment[t]]);
    };
    // Step t's next segment, then the grains it completed: those below its last A (whose sums
    // are still held) and below the next segment's first A.
    const auto take = [&](std::size_t t) {
      const std::size_t s = next_segment[t]++;
      segment_contacts(s, held[t]);
      std::size_t complete = grains_.size();
      if (s + 1 < segments_) {
        complete = first_a_[s + 1];
        if (held[t].grain != HeldLoads::kNone) complete = std::min(complete, held[t].grain);
      } else {
        store_held(held[t]);
      }
      if (complete > advanced[t]) {
        advance(advanced[t], complete);
        advanced[t] = complete;
      }
    };
    for (int sweep = 0; sweep < sweeps; ++sweep) {
      std::fill(next_segment.begin(), next_segment.end(), 0);
      std::fill(advanced.begin(), advanced.end(), 0);
      while (next_segment[d - 1] < segments_) {
        if (ready(0)) take(0);
        for (std::size_t t = 1; t < d; ++t)
          while (ready(t)) take(t);
      }
    }
  }

  std::uint64_t digest() const {
    BitDigest d;
    d.add_all(grains_.records);
    d.add_all(grains_.load_records);
    const ContactHistories& h = store_.history;
    for (const auto* v : {&h.f_s, &h.f_r, &h.m_s, &h.u_n_prev}) d.add_all(*v);
    return d.value();
  }

 private:
  // Segment s's contacts onto the loads; `held`: that step's A sums.
  void segment_contacts(std::size_t s, HeldLoads& held) {
    const std::size_t end = std::min((s + 1) * segment_, store_.size());
    for (std::size_t batch = s * segment_; batch < end; batch += kBatch) {
      const std::size_t n = std::min(kBatch, end - batch);
      kernel_(batch_input(store_, batch, grains_), n, lanes_, false);
      std::int64_t statuses = 0;
      for (std::size_t l = 0; l < n; ++l) statuses |= lanes_.status[l];
      if (statuses != ContactBatch::fast) throw LaneNotFast{};
      scatter_(store_.keys.data() + batch, n, lanes_, grains_.load_records.data(), held);
    }
  }
  void store_held(HeldLoads& held) {
    if (held.grain == HeldLoads::kNone) return;
    std::copy(held.sums, held.sums + kLoadRecordDoubles,
              grains_.load_records.data() + kLoadRecordDoubles * held.grain);
    held.grain = HeldLoads::kNone;
  }
  // The leapfrog of grains [begin, end) (no body force, no applied loads: the bench panel's),
  // their loads cleared after.
  void advance(std::size_t begin, std::size_t end) {
    double* const records = grains_.records.data();
    double* const loads = grains_.load_records.data();
    for (std::size_t i = begin; i < end; ++i) {
      double* const q = records + kGrainRecordDoubles * i;
      double* const f = loads + kLoadRecordDoubles * i;
      const std::uint8_t held = grains_.held[i];
      if (!(held & hold_x)) q[slot_vx] += dt_ * (f[load_fx] / q[slot_m]);
      if (!(held & hold_y)) q[slot_vy] += dt_ * (f[load_fy] / q[slot_m]);
      if (!(held & hold_theta)) q[slot_omega] += dt_ * (f[load_moment] / grains_.I[i]);
      q[slot_x] += dt_ * q[slot_vx];
      q[slot_y] += dt_ * q[slot_vy];
      q[slot_theta] += dt_ * q[slot_omega];
      f[load_fx] = f[load_fy] = f[load_moment] = 0.0;
    }
  }

  Grains grains_;
  ContactStore store_;
  double dt_;
  ContactKernel kernel_;
  PlainScatter scatter_;
  ContactBatch lanes_;
  std::size_t segment_, segments_ = 0;
  std::vector<std::uint32_t> first_a_;  // each segment's first A (and the grain count at the end)
  std::vector<std::uint32_t> reach_;    // 1 + the largest grain each segment touches
};

// The schedules' digests after 24 steps from one shaken state: equal, or the probe is wrong.
bool schedules_agree(const Simulation& sim, std::size_t segment) {
  ProbeStep separate(sim, segment), four(sim, segment), eight(sim, segment);
  for (ProbeStep* p : {&separate, &four, &eight}) {
    Grains& g = p->grains();
    for (std::size_t i = 0; i < g.size(); ++i) {
      if (g.held[i]) continue;
      const double u = static_cast<double>((i * 2654435761u) % 1000) / 1000.0 - 0.5;
      g.vx[i] = 1e-3 * u;  // m/s
      g.vy[i] = -7e-4 * u;
      g.omega[i] = 0.05 * u;  // rad/s
    }
  }
  separate.separate_passes(24);
  four.wavefront(4, 6);
  eight.wavefront(8, 3);
  const std::uint64_t d = separate.digest();
  std::printf("%zu grains, %zu contacts, segments of %zu: digests %016llx %016llx %016llx\n",
              sim.grains.size(), separate.contacts(), segment, static_cast<unsigned long long>(d),
              static_cast<unsigned long long>(four.digest()),
              static_cast<unsigned long long>(eight.digest()));
  return four.digest() == d && eight.digest() == d;
}

double seconds() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rolldem-wavefront: several steps a sweep against separate passes",
               "rolldem-wavefront"};
  int columns = 44, rows = 23, blocks = 4, repeats = 3;
  std::size_t segment = 1024;
  std::vector<int> depths{4, 6, 8};
  bool check_only = false;
  app.add_option("--columns", columns, "lattice columns")
      ->check(CLI::Range(2, 1 << 20))
      ->capture_default_str();
  app.add_option("--rows", rows, "grains in a long column")
      ->check(CLI::Range(2, 1 << 20))
      ->capture_default_str();
  app.add_option("--blocks", blocks, "timed blocks of 24 steps a repeat")
      ->check(CLI::Range(1, 1 << 20))
      ->capture_default_str();
  app.add_option("--repeats", repeats, "timed repeats (median reported)")
      ->check(CLI::Range(1, 1000))
      ->capture_default_str();
  app.add_option("--segment", segment, "contacts a segment (a multiple of 16)")
      ->check(CLI::Range(std::size_t{16}, std::size_t{1} << 30))
      ->check([](const std::string& s) {
        return std::stoul(s) % 16 == 0 ? "" : "not a multiple of 16";
      })
      ->capture_default_str();
  app.add_option("--steps-a-sweep", depths, "steps a sweep, each a divisor of 24 (comma-separated)")
      ->delimiter(',')
      ->check(CLI::IsMember({2, 3, 4, 6, 8, 12, 24}))
      ->capture_default_str();
  app.add_flag("--check-only", check_only, "only check that the schedules give the same bits");
  if (const int code = parse_or_exit_code(app, argc, argv); code >= 0) return code;

  Simulation sim(kBenchSkin);
  add_bench_panel(sim, columns, rows, RollingCase::C);
  sim.dt = kScaleDt;
  sim.threads = 1;
  sim.run(20);  // the pairs built and the histories set, the sliding guesses past
  try {
    if (!schedules_agree(sim, segment)) {
      std::fprintf(stderr, "rolldem-wavefront: the schedules give different bits\n");
      return 1;
    }
    if (check_only) return 0;
    ProbeStep probe(sim, segment);
    const int steps = 24 * blocks;
    std::vector<std::vector<double>> times(depths.size() + 2);
    for (int r = 0; r < repeats; ++r) {
      double start = seconds();
      probe.separate_passes(steps);
      times[0].push_back(seconds() - start);
      for (std::size_t k = 0; k < depths.size(); ++k) {
        start = seconds();
        probe.wavefront(depths[k], steps / depths[k]);
        times[k + 1].push_back(seconds() - start);
      }
      start = seconds();
      sim.run(steps);
      times.back().push_back(seconds() - start);
    }
    const double per = 1e9 / (static_cast<double>(sim.grains.size()) * steps);
    std::printf("medians of %d x %d steps, ns/particle-step: separate passes %.2f", repeats, steps,
                median_of(times[0]) * per);
    for (std::size_t k = 0; k < depths.size(); ++k)
      std::printf(", %d a sweep %.2f (x%.3f)", depths[k], median_of(times[k + 1]) * per,
                  median_of(times[0]) / median_of(times[k + 1]));
    std::printf("; the engine's step %.2f\n", median_of(times.back()) * per);
  } catch (const LaneNotFast&) {
    std::fprintf(stderr,
                 "rolldem-wavefront: a contact needs the scalar law (sliding, opening or first "
                 "met), which the probe's step does not have\n");
    return 1;
  }
  return 0;
}
