// rolldem-bench: force pass + broad phase + integration on the panel's dense hexagonal
// packing (4950 grains, pre-compressed, perimeter held so every contact stays closed).
// Prints the median over repeats of ns per particle-step and per contact-step. --threads N runs
// the step's loops on N threads (the results do not depend on N); --threads 1,2 takes turns
// repeat by repeat on the same run and prints the ratios of the rates (in separate runs minutes
// apart, a VM's host moves them by more than any change: tools/bench_threads.sh), and with
// --one-thread-cpus 0,1 the 1-thread repeats take turns pinned to each CPU named (a VM's vCPUs
// can differ in speed; 2 threads reach at best the sum of the two). It also prints the peak
// resident memory (VmHWM) per grain. --write-lammps-data FILE writes the same packing as a
// LAMMPS data file (atom_style sphere, perimeter grains type 2) and exits: tools/lammps_compare.sh.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <fstream>
#include <numbers>
#include <sched.h>
#include <string>
#include <vector>

#include "bench_panel.h"
#include "bit_digest.h"
#include "contact_flags.h"

using namespace rolldem;

namespace {

// FNV-1a over the bits of the grains' state and the contact histories: the same digest means the
// same state, bit for bit (it does not depend on --threads).
std::uint64_t state_digest(const Simulation& sim) {
  BitDigest digest;
  const Grains& g = sim.grains;
  const auto add_field = [&](const auto& field) {
    for (double v : field) digest.add(v);
  };
  add_field(g.x), add_field(g.y), add_field(g.theta);
  add_field(g.vx), add_field(g.vy), add_field(g.omega);
  const ContactHistories& history = sim.contacts().history;
  for (std::size_t c = 0; c < history.size(); ++c) {
    const ContactHistory h = history.get(c);
    for (double v : {h.f_s, h.f_r, h.m_s, h.u_n_prev}) digest.add(v);
  }
  return digest.value();
}

// CPU time of the whole process (all its threads), ns: on a machine shared with other work it
// counts only the time this process ran, where the wall clock also counts the time it waited.
double process_cpu_ns() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return 1e9 * double(t.tv_sec) + double(t.tv_nsec);
}

// A field of /proc/self/status in bytes (VmRSS, VmHWM: the peak), 0 where unavailable.
std::size_t proc_status_bytes(const char* field) {
  std::ifstream status("/proc/self/status");
  std::string line;
  const std::size_t len = std::strlen(field);
  while (std::getline(status, line))
    if (line.compare(0, len, field) == 0 && line.size() > len && line[len] == ':')
      return std::stoull(line.substr(len + 1)) * 1024;  // the kernel writes kB
  return 0;
}

// The packing as a LAMMPS data file (units si, atom_style sphere, 2d): grains held by the
// benchmark (the perimeter) are type 2, the others type 1; the density gives rolldem's mass for a
// sphere (LAMMPS's 4/3 pi r^3 rho; the input sets the mass again explicitly). The title line
// carries what the input needs: dt, the mass and the skin.
bool write_lammps_data(const std::string& path, const Grains& g, const std::vector<double>& x0,
                       const std::vector<double>& y0, double dt, double skin) {
  std::FILE* f = std::fopen(path.c_str(), "w");
  if (!f) return false;
  double x_lo = x0[0], x_hi = x0[0], y_lo = y0[0], y_hi = y0[0], r_max = 0.0;
  for (std::size_t i = 0; i < g.size(); ++i) {
    x_lo = std::min(x_lo, x0[i]);
    x_hi = std::max(x_hi, x0[i]);
    y_lo = std::min(y_lo, y0[i]);
    y_hi = std::max(y_hi, y0[i]);
    r_max = std::max(r_max, g.r[i]);
  }
  const double margin = 4.0 * r_max;
  std::fprintf(f, "rolldem-bench packing: dt=%.17g mass=%.17g radius=%.17g skin=%.17g grains=%zu\n\n",
               dt, g.m[0], g.r[0], skin, g.size());
  std::fprintf(f, "%zu atoms\n2 atom types\n\n", g.size());
  std::fprintf(f, "%.17g %.17g xlo xhi\n%.17g %.17g ylo yhi\n%.17g %.17g zlo zhi\n\n",
               x_lo - margin, x_hi + margin, y_lo - margin, y_hi + margin, -margin, margin);
  std::fprintf(f, "Atoms # sphere\n\n");
  for (std::size_t i = 0; i < g.size(); ++i) {
    const double density = g.m[i] / (4.0 / 3.0 * std::numbers::pi * g.r[i] * g.r[i] * g.r[i]);
    std::fprintf(f, "%zu %d %.17g %.17g %.17g %.17g 0\n", i + 1, g.held[i] ? 2 : 1, 2.0 * g.r[i],
                 density, x0[i], y0[i]);
  }
  return std::fclose(f) == 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rolldem-bench: speed of one step on the dense S.G. panel packing", "rolldem-bench"};
  int steps = 2000, repeats = 7, columns = 100, rows = 50;
  std::vector<int> thread_counts{1}, one_thread_cpus;
  std::string rolling = "C";
  double compression = kBenchCompression, dt_given = 0.0;
  std::string lammps_data;
  app.add_option("--steps", steps, "steps per repeat")->check(CLI::Range(1, 1 << 30))->capture_default_str();
  app.add_option("--repeats", repeats, "timed repeats (median reported)")->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--columns", columns, "lattice columns")->check(CLI::Range(2, 1 << 20))->capture_default_str();
  app.add_option("--rows", rows, "grains in a long column")->check(CLI::Range(2, 1 << 20))->capture_default_str();
  app.add_option("--rolling", rolling, "the paper's rolling case")->check(CLI::IsMember({"none", "A", "B", "C"}))->capture_default_str();
  app.add_option("--compression", compression, "spacing shrink that closes the contacts, -")->check(finite_positive())->capture_default_str();
  app.add_option("--threads", thread_counts,
                 "threads of the step's loops; several (comma-separated) take turns, repeat by "
                 "repeat, on the same run, each with its own median, and their rates' ratios to "
                 "the first")
      ->delimiter(',')
      ->check(CLI::Range(1, 1024))
      ->capture_default_str();
  app.add_option("--one-thread-cpus", one_thread_cpus,
                 "CPUs (comma-separated) the 1-thread repeats take turns on, pinned, each with "
                 "its own median (default: not pinned)")
      ->delimiter(',')
      ->check(CLI::Range(0, CPU_SETSIZE - 1));
  app.add_option("--dt", dt_given, "time step, s (default: half the estimated spring limit)")->check(finite_positive());
  app.add_option("--write-lammps-data", lammps_data, "write the packing as a LAMMPS data file and exit");
  std::vector<std::string> simd_names{simd_level_name(SimdLevel::best)};
  std::vector<SimdLevel> simd_choices;
  std::vector<std::string> simd_choice_names;
  for (SimdLevel level : {SimdLevel::best, SimdLevel::scalar, SimdLevel::baseline,
                          SimdLevel::avx2, SimdLevel::avx512}) {
    simd_choices.push_back(level);
    simd_choice_names.push_back(simd_level_name(level));
  }
  app.add_option("--simd", simd_names,
                 "builds of the force pass's fast path; several (comma-separated) take turns, "
                 "repeat by repeat, on the same run, each with its own median")
      ->delimiter(',')
      ->check(CLI::IsMember(simd_choice_names))
      ->capture_default_str();
  if (const ParseOutcome parsed = parse_command_line(app, argc, argv); !parsed.go_on())
    return report(parsed);
  std::vector<SimdLevel> simd_levels;
  for (const std::string& name : simd_names) {
    for (SimdLevel level : simd_choices)
      if (name == simd_level_name(level)) simd_levels.push_back(level);
    if (!simd_level_supported(simd_levels.back()))
      return report(input_error("rolldem-bench", "--simd " + name + ": this CPU lacks it"));
  }

  // The CPUs this process may run on: the 2-thread repeats (and the team's threads, made then)
  // get them all back after a pinned 1-thread repeat.
  cpu_set_t allowed;
  if (sched_getaffinity(0, sizeof allowed, &allowed) != 0) CPU_ZERO(&allowed);
  for (int cpu : one_thread_cpus)
    if (!CPU_ISSET(cpu, &allowed))
      return report(input_error("rolldem-bench", "--one-thread-cpus " + std::to_string(cpu) +
                                                     ": not a CPU this process may run on"));
  const auto pin_to = [&](int cpu) {  // to `cpu`, or (-1) back to all allowed
    cpu_set_t set = allowed;
    if (cpu >= 0) {
      CPU_ZERO(&set);
      CPU_SET(cpu, &set);
    }
    return sched_setaffinity(0, sizeof set, &set) == 0;
  };

  Simulation sim(kBenchSkin);
  const RollingCase rc = rolling == "none" ? RollingCase::none
                         : rolling == "A"  ? RollingCase::A
                         : rolling == "B"  ? RollingCase::B
                                           : RollingCase::C;
  sim.threads = thread_counts.front();
  const std::size_t n = add_bench_panel(sim, columns, rows, rc, compression);
  std::vector<double> x0, y0;  // the packing as built, for --write-lammps-data only
  if (!lammps_data.empty()) x0 = sim.grains.x.values(), y0 = sim.grains.y.values();
  sim.dt = 1e-7;
  sim.step();
  const std::size_t rss_built = proc_status_bytes("VmRSS");
  if (dt_given > 0.0) {
    sim.dt = dt_given;
  } else {
    const StabilityEstimate s = sim.stability();
    sim.dt = 0.5 * s.dt_springs_only;
  }
  if (!lammps_data.empty()) {
    if (!write_lammps_data(lammps_data, sim.grains, x0, y0, sim.dt, sim.broad_phase().skin())) {
      std::fprintf(stderr, "rolldem-bench: cannot write %s\n", lammps_data.c_str());
      return 1;
    }
    std::printf("wrote %s: %zu grains, dt %.17g s\n", lammps_data.c_str(), n, sim.dt);
    return 0;
  }
  sim.run(100);  // warm-up
  // Repeat r runs variant r % V, a build and a thread count (simd_levels x thread_counts): they
  // take turns on the same state (they give the same bits, so the digest is that of any one).
  // A 1-thread count becomes one variant a CPU of --one-thread-cpus.
  struct Variant {
    SimdLevel simd;
    int threads;
    int cpu;  // -1: not pinned
  };
  std::vector<Variant> variants;
  for (SimdLevel level : simd_levels)
    for (int threads : thread_counts) {
      if (threads > 1 || one_thread_cpus.empty()) variants.push_back({level, threads, -1});
      else
        for (int cpu : one_thread_cpus) variants.push_back({level, 1, cpu});
    }
  const std::size_t per_level = variants.size() / simd_levels.size();
  const std::size_t n_variants = variants.size();
  std::vector<std::vector<double>> ns_particle(n_variants), ns_contact(n_variants),
      cpu_particle(n_variants);
  for (int r = 0; r < repeats * static_cast<int>(n_variants); ++r) {
    const std::size_t k = static_cast<std::size_t>(r) % n_variants;
    sim.simd = variants[k].simd;
    sim.threads = variants[k].threads;
    if (!one_thread_cpus.empty() && !pin_to(variants[k].cpu)) {
      std::fprintf(stderr, "rolldem-bench: --one-thread-cpus: cannot run on CPU %d\n",
                   variants[k].cpu);
      return 1;
    }
    const double cpu0 = process_cpu_ns();
    const auto t0 = std::chrono::steady_clock::now();
    sim.run(steps);
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    cpu_particle[k].push_back((process_cpu_ns() - cpu0) / (double(steps) * double(n)));
    ns_particle[k].push_back(ns / (double(steps) * double(n)));
    ns_contact[k].push_back(ns / (double(steps) * double(sim.last_step().active_contacts)));
  }
  if (!one_thread_cpus.empty()) pin_to(-1);
  std::printf("grains %zu, closed contacts %zu, candidate pairs %zu, rolling %s, dt %.4g s, threads",
              n, sim.last_step().active_contacts, sim.contacts().size(), rolling.c_str(), sim.dt);
  for (std::size_t t = 0; t < thread_counts.size(); ++t)
    std::printf("%s%d", t ? "," : " ", thread_counts[t]);
  std::printf("\n");
  for (int threads : thread_counts) {
    if (threads == 1) continue;
    sim.threads = threads;
    const ThreadBalance balance = sim.thread_balance();
    std::printf("%d threads' shares at the end:", threads);
    for (int k = 0; k < balance.threads(); ++k) std::printf(" %.3f", balance.share(k));
    std::printf(" (the cuts moved %llu times)\n",
                static_cast<unsigned long long>(balance.version()));
  }
  std::printf("state digest after %lld steps: %016llx\n", static_cast<long long>(sim.step_count()),
              static_cast<unsigned long long>(state_digest(sim)));
  for (std::size_t k = 0; k < n_variants; ++k) {
    const double np = median_of(ns_particle[k]), nc = median_of(ns_contact[k]);
    std::string label;
    if (simd_levels.size() > 1 || variants[k].simd != SimdLevel::best)
      label += std::string("simd ") + simd_level_name(variants[k].simd) + ", ";
    if (per_level > 1)
      label += std::to_string(variants[k].threads) +
               (variants[k].threads > 1 ? " threads, " : " thread, ");
    if (variants[k].cpu >= 0) label += "on CPU " + std::to_string(variants[k].cpu) + ", ";
    if (!label.empty()) label.replace(label.size() - 2, 2, ": ");
    std::printf("%smedian of %d x %d steps: %.2f ns/particle-step, %.2f ns/contact-step, %.3g particle-steps/s\n",
                label.c_str(), repeats, steps, np, nc, 1e9 / np);
    const double cpu = median_of(cpu_particle[k]);
    std::printf("%sprocess CPU time: median %.2f ns/particle-step (all threads), %.3g particle-steps per CPU-second; CPU/wall %.0f%%\n",
                label.c_str(), cpu, 1e9 / cpu, 100.0 * cpu / np);
  }
  // Each variant after a build's first against the first: the ratio of the median rates, and
  // the median of the rounds' ratios (the repeats of a round ran one after the other, under the
  // same host). With pinned 1-thread variants, each later variant also against their mean.
  for (std::size_t first = 0; first < n_variants; first += per_level) {
    const std::size_t pinned = variants[first].cpu >= 0 ? one_thread_cpus.size() : 1;
    const auto ratios = [&](const char* against, const std::vector<std::size_t>& base,
                            std::size_t k) {
      // Rate of k over the mean rate of `base`, per round and of the medians.
      const auto over = [&](const auto& rate_of) {
        double mean = 0.0;
        for (std::size_t b : base) mean += rate_of(b) / double(base.size());
        return rate_of(k) / mean;
      };
      std::vector<double> rounds;
      for (int i = 0; i < repeats; ++i)
        rounds.push_back(over([&](std::size_t v) { return 1.0 / ns_particle[v][i]; }));
      std::printf("  %s: %.3f (ratio of the medians), %.3f (median of %d rounds, %.3f-%.3f)\n",
                  against, over([&](std::size_t v) { return 1.0 / median_of(ns_particle[v]); }),
                  median_of(rounds), repeats, *std::min_element(rounds.begin(), rounds.end()),
                  *std::max_element(rounds.begin(), rounds.end()));
    };
    for (std::size_t k = first + 1; k < first + per_level; ++k) {
      if (variants[k].threads == variants[first].threads) continue;  // another pinned CPU
      std::printf("rate of %d threads%s:\n", variants[k].threads,
                  simd_levels.size() > 1
                      ? (std::string(", simd ") + simd_level_name(variants[k].simd)).c_str()
                      : "");
      std::vector<std::size_t> mean_of;
      for (std::size_t p = 0; p < pinned; ++p) {
        const Variant& base = variants[first + p];
        const std::string against =
            "against " + std::to_string(base.threads) + " thread" + (base.threads > 1 ? "s" : "") +
            (base.cpu >= 0 ? " on CPU " + std::to_string(base.cpu) : std::string());
        ratios(against.c_str(), {first + p}, k);
        mean_of.push_back(first + p);
      }
      if (pinned > 1) ratios("against the mean of those CPUs", mean_of, k);
    }
  }
  // How many steps took their box test from the step before's leapfrog (broad_phase.h).
  std::printf("box tests taken from the leapfrog: %lld of %lld steps\n",
              static_cast<long long>(sim.broad_phase().box_tests_skipped()),
              static_cast<long long>(sim.step_count()));
  // Peak resident memory of the whole process (the stability estimate's temporaries included,
  // unless --dt skipped it) and the resident memory once the first step had built everything.
  const std::size_t hwm = proc_status_bytes("VmHWM"), rss = proc_status_bytes("VmRSS");
  std::printf("memory: peak RSS (VmHWM) %.1f MiB = %.0f B/grain; RSS after the first step %.0f B/grain, now %.0f B/grain\n",
              hwm / 1048576.0, double(hwm) / double(n), double(rss_built) / double(n),
              double(rss) / double(n));
  return 0;
}
