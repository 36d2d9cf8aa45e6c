// rolldem-bench: force pass + broad phase + integration on the panel's dense hexagonal
// packing (4950 grains, pre-compressed, perimeter held so every contact stays closed).
// Prints the median over repeats of ns per particle-step and per contact-step. --threads N runs
// the force pass on N OpenMP threads (the results do not depend on N).
#include <algorithm>
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

#include "contact_flags.h"
#include "hex_lattice.h"
#include "panel.h"

using namespace rolldem;

namespace {

// FNV-1a over the bits of the grains' state and the contact histories: the same digest means the
// same state, bit for bit (it does not depend on --threads).
std::uint64_t state_digest(const Simulation& sim) {
  std::uint64_t hash = 0xcbf29ce484222325ull;
  const auto add = [&](double v) {
    unsigned char bytes[sizeof v];
    std::memcpy(bytes, &v, sizeof v);
    for (unsigned char b : bytes) hash = (hash ^ b) * 0x100000001b3ull;
  };
  const Grains& g = sim.grains;
  for (const std::vector<double>* field : {&g.x, &g.y, &g.theta, &g.vx, &g.vy, &g.omega})
    for (double v : *field) add(v);
  for (const ContactHistory& h : sim.contacts().history)
    for (double v : {h.f_s, h.f_r, h.m_s, h.u_n_prev}) add(v);
  return hash;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"rolldem-bench: speed of one step on the dense S.G. panel packing", "rolldem-bench"};
  int steps = 2000, repeats = 7, columns = 100, rows = 50, threads = 1;
  std::string rolling = "C";
  double compression = 1e-4;
  app.add_option("--steps", steps, "steps per repeat")->check(CLI::Range(1, 1 << 30))->capture_default_str();
  app.add_option("--repeats", repeats, "timed repeats (median reported)")->check(CLI::Range(1, 1000))->capture_default_str();
  app.add_option("--columns", columns, "lattice columns")->check(CLI::Range(2, 1 << 20))->capture_default_str();
  app.add_option("--rows", rows, "grains in a long column")->check(CLI::Range(2, 1 << 20))->capture_default_str();
  app.add_option("--rolling", rolling, "the paper's rolling case")->check(CLI::IsMember({"none", "A", "B", "C"}))->capture_default_str();
  app.add_option("--compression", compression, "spacing shrink that closes the contacts, -")->check(finite_positive())->capture_default_str();
  app.add_option("--threads", threads, "OpenMP threads of the force pass")->check(CLI::Range(1, 1024))->capture_default_str();
  if (const ParseOutcome parsed = parse_command_line(app, argc, argv); !parsed.go_on())
    return report(parsed);

  Simulation sim(5e-4);
  const RollingCase rc = rolling == "none" ? RollingCase::none
                         : rolling == "A"  ? RollingCase::A
                         : rolling == "B"  ? RollingCase::B
                                           : RollingCase::C;
  sim.threads = threads;
  sim.grain_contact = sim.wall_contact = panel_contact(rc);  // Table I with the rolling case
  HexLatticeDef def;
  def.columns = columns;
  def.rows = rows;
  def.compression = compression;
  def.hold_perimeter = true;
  const std::size_t n = add_hex_lattice(sim, def);
  sim.dt = 1e-7;
  sim.step();
  const StabilityEstimate s = sim.stability();
  sim.dt = 0.5 * s.dt_springs_only;
  sim.run(100);  // warm-up
  std::vector<double> ns_particle, ns_contact;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    sim.run(steps);
    const double ns = std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count();
    ns_particle.push_back(ns / (double(steps) * double(n)));
    ns_contact.push_back(ns / (double(steps) * double(sim.last_step().active_contacts)));
  }
  auto median = [](std::vector<double> v) {
    std::sort(v.begin(), v.end());
    return v[v.size() / 2];
  };
  const double np = median(ns_particle), nc = median(ns_contact);
  std::printf("grains %zu, closed contacts %zu, candidate pairs %zu, rolling %s, dt %.4g s, threads %d\n",
              n, sim.last_step().active_contacts, sim.contacts().size(), rolling.c_str(), sim.dt,
              threads);
  std::printf("state digest after %lld steps: %016llx\n", static_cast<long long>(sim.step_count()),
              static_cast<unsigned long long>(state_digest(sim)));
  std::printf("median of %d x %d steps: %.2f ns/particle-step, %.2f ns/contact-step, %.3g particle-steps/s\n",
              repeats, steps, np, nc, 1e9 / np);
  return 0;
}
