// The executables' parse layers (scenes/panel_cli.h, scenes/pair_cli.h) fed thousands of
// random and malformed command lines: each must end in a clean acceptance (every value finite
// and within its documented range, the relations holding) or a clean refusal (exit code 2 and
// one line naming the problem), never a crash, an exception or a hang.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "pair_cli.h"
#include "panel_cli.h"

using namespace rolldem;

namespace {

// Values that probe the edges: valid, out of range, non-finite, malformed, lists, binary.
const std::vector<std::string> kValues = {
    "0", "-0", "1", "-1", "0.5", "2.5e8", "1e-7", "1e-320", "1e308", "-1e308", "1e400", "nan",
    "NaN", "inf", "-inf", "0x1p-3", "1e", "e5", ".", "-", "--", "", " ", "abc", "1,2", "0.01,0.02",
    ",", "0.1,,0.2", "1 2", "3steps", "0.003m", "20000steps", "-5steps", "1.5steps", "m", "steps",
    "small", "large", "random", "rows", "columns", "none", "A", "C", "paper", "torque", "auto",
    "exp", "linear", "disk", "wall", "sphere", "clamp", "euler", "velocity-verlet", "64", "65", "1125899906842624",
    "99999999999999999999", "18446744073709551616", "/nonexistent/file.bin", "=", "--=1",
    std::string(600, '9'), std::string("\xff\xfe\x01", 3), std::string("1\0" "2", 3)};

std::vector<std::string> panel_flags() {
  return {"--grains", "--seed", "--orientation", "--rolling", "--normal-law", "--k-n", "--c-n",
          "--k-s", "--c-s", "--mu-s", "--k-r", "--c-r", "--mu-r", "--k-theta", "--c-theta",
          "--rolling-eccentricity", "--rolling-force", "--plate-mu", "--rate", "--dt",
          "--dt-rule", "--dt-safety", "--moment-dashpot", "--integrator", "--until", "--steps", "--snapshots",
          "--load-interval", "--threads", "--out", "--checkpoint-every", "--restart",
          "--no-pictures", "--bogus", "-x"};
}

std::vector<std::string> pair_flags() {
  return {"--body-b", "--r-a", "--r-b", "--rho", "--mass-model", "--thickness", "--x-a", "--y-a",
          "--x-b", "--y-b", "--vx-a", "--vy-a", "--omega-a", "--vx-b", "--vy-b", "--omega-b",
          "--fixed-b", "--gravity-x", "--gravity-y", "--force-a-x", "--force-a-y", "--moment-a",
          "--k-n", "--c-n", "--k-s", "--mu-s", "--k-r", "--k-theta", "--c-theta",
          "--rolling-eccentricity", "--rolling-force", "--normal-law", "--integrator", "--dt",
          "--dt-rule", "--t-end", "--every", "--allow-unstable", "--stability", "--out", "--bogus"};
}

// A random command line after `base`: flags with values, flags without, stray values,
// `--flag=value`, and now and then raw random bytes.
std::vector<std::string> random_line(std::mt19937_64& rng, const std::vector<std::string>& flags,
                                     std::vector<std::string> base = {}) {
  auto pick = [&](const std::vector<std::string>& from) {
    return from[std::uniform_int_distribution<std::size_t>(0, from.size() - 1)(rng)];
  };
  std::vector<std::string> line{"prog"};
  line.insert(line.end(), base.begin(), base.end());
  const int tokens = std::uniform_int_distribution<int>(0, 9)(rng);
  for (int t = 0; t < tokens; ++t) {
    switch (std::uniform_int_distribution<int>(0, 9)(rng)) {
      case 0: line.push_back(pick(kValues)); break;
      case 1: line.push_back(pick(flags) + "=" + pick(kValues)); break;
      case 2: {
        std::string bytes(std::uniform_int_distribution<int>(1, 12)(rng), ' ');
        for (char& c : bytes) c = static_cast<char>(std::uniform_int_distribution<int>(1, 255)(rng));
        line.push_back(bytes);
        break;
      }
      case 3: line.push_back(pick(flags)); break;
      default:
        line.push_back(pick(flags));
        line.push_back(pick(kValues));
    }
  }
  return line;
}

std::vector<const char*> argv_of(const std::vector<std::string>& line) {
  std::vector<const char*> argv;
  for (const std::string& s : line) argv.push_back(s.c_str());
  return argv;
}

std::string shown(const std::vector<std::string>& line) {
  std::string out;
  for (const std::string& s : line) out += "'" + s + "' ";
  return out;
}

// A refusal is exit code 2 and one line "PROGRAM: error: something".
void expect_clean_refusal(const ParseOutcome& o, const std::string& program,
                          const std::vector<std::string>& line) {
  EXPECT_EQ(o.text.find('\n'), std::string::npos) << shown(line) << "-> " << o.text;
  EXPECT_EQ(o.text.rfind(program + ": error: ", 0), 0u) << shown(line) << "-> " << o.text;
  EXPECT_GT(o.text.size(), program.size() + 10) << shown(line);
}

void expect_finite_law(const ContactParams& p, const std::vector<std::string>& line) {
  for (double v : {p.k_n, p.c_n, p.k_s, p.c_s, p.mu_s, p.k_r, p.c_r, p.mu_r, p.k_theta, p.c_theta,
                   p.rolling_eccentricity})
    EXPECT_TRUE(std::isfinite(v) && v >= 0.0) << shown(line);
}

constexpr int kCases = 4000;

}  // namespace

TEST(CommandLineFuzz, PanelParsesCleanlyOrRefusesInOneLine) {
  std::mt19937_64 rng(2026);
  const std::vector<std::string> flags = panel_flags();
  int accepted = 0, refused = 0;
  for (int n = 0; n < kCases && !testing::Test::HasFailure(); ++n) {
    const std::vector<std::string> line = random_line(rng, flags);
    std::vector<const char*> argv = argv_of(line);
    PanelCommand c;
    const ParseOutcome o = parse_panel_command(static_cast<int>(argv.size()), argv.data(), c);
    ASSERT_TRUE(o.exit_code == -1 || o.exit_code == 0 || o.exit_code == 2) << shown(line);
    if (o.exit_code == 2) {
      ++refused;
      expect_clean_refusal(o, "rolldem-panel", line);
    } else if (o.go_on()) {
      ++accepted;
      const SceneRunOptions& r = c.run;
      expect_finite_law(c.def.contact, line);
      EXPECT_TRUE(std::isfinite(c.def.plate_mu) && c.def.plate_mu >= 0.0) << shown(line);
      EXPECT_TRUE(c.def.rate >= 1e-6 && c.def.rate <= 100.0) << shown(line);
      EXPECT_TRUE(std::isfinite(r.dt) && r.dt >= 0.0) << shown(line);
      EXPECT_TRUE(r.dt_safety >= 1e-6 && r.dt_safety <= 1.0) << shown(line);
      EXPECT_TRUE(std::isfinite(r.until) && r.until > 0.0) << shown(line);
      EXPECT_TRUE(std::isfinite(r.load_interval) && r.load_interval > 0.0) << shown(line);
      EXPECT_TRUE(std::isfinite(r.checkpoint_every) && r.checkpoint_every >= 0.0) << shown(line);
      EXPECT_TRUE(c.flags.threads >= 0 && c.flags.threads <= 64) << shown(line);
      EXPECT_TRUE(r.steps >= 0 && r.steps <= (1LL << 50)) << shown(line);
      ASSERT_FALSE(r.snapshots.empty()) << shown(line);
      for (double s : r.snapshots)
        EXPECT_TRUE(std::isfinite(s) && s > 0.0 && (r.steps > 0 || s <= r.until)) << shown(line);
      EXPECT_FALSE(r.out.empty()) << shown(line);
    }
  }
  // Both outcomes were exercised in earnest.
  EXPECT_GT(accepted, kCases / 20);
  EXPECT_GT(refused, kCases / 2);
  std::printf("panel: %d command lines, %d accepted, %d refused\n", kCases, accepted, refused);
}

TEST(CommandLineFuzz, PairParsesAndSetsUpCleanlyOrRefusesInOneLine) {
  std::mt19937_64 rng(7);
  const std::vector<std::string> flags = pair_flags();
  int accepted = 0, refused = 0;
  for (int n = 0; n < kCases && !testing::Test::HasFailure(); ++n) {
    // Half the lines start from a valid impact (the default centres coincide).
    const std::vector<std::string> line =
        random_line(rng, flags, n % 2 ? std::vector<std::string>{"--y-a=0.0101", "--t-end=1e-4"}
                                      : std::vector<std::string>{});
    std::vector<const char*> argv = argv_of(line);
    PairCommand c;
    ParseOutcome o = parse_pair_command(static_cast<int>(argv.size()), argv.data(), c);
    if (o.go_on()) {
      // The set-up checks too, with the stability estimate of the lab built from it; --out is
      // left out so that the fuzz writes no probe files (tests/pair_cli_test.sh checks it).
      c.out.clear();
      const PairLab lab(c.lab);
      o = check_pair_setup(c, lab);
      if (o.go_on()) {
        ++accepted;
        expect_finite_law(c.lab.contact, line);
        const PairLabConfig& l = c.lab;
        for (double v : {l.r_a, l.r_b, l.rho, l.thickness, l.position_a.x, l.position_a.y,
                         l.position_b.x, l.position_b.y, l.velocity_a.x, l.velocity_a.y,
                         l.velocity_b.x, l.velocity_b.y, l.omega_a, l.omega_b, l.gravity.x,
                         l.gravity.y, l.force_a.x, l.force_a.y, l.moment_a, l.t_end, l.dt})
          EXPECT_TRUE(std::isfinite(v)) << shown(line);
        EXPECT_TRUE(l.r_a > 0.0 && l.r_b > 0.0 && l.rho > 0.0 && l.every >= 1) << shown(line);
        if (!c.stability) {
          EXPECT_TRUE(std::isfinite(lab.dt()) && lab.dt() > 0.0) << shown(line);
          EXPECT_LE(l.t_end / lab.dt(), 1e10) << shown(line);
        }
      }
    }
    ASSERT_TRUE(o.exit_code == -1 || o.exit_code == 0 || o.exit_code == 2) << shown(line);
    if (o.exit_code == 2) {
      ++refused;
      expect_clean_refusal(o, "rolldem-pair", line);
    }
  }
  EXPECT_GT(accepted, kCases / 20);
  EXPECT_GT(refused, kCases / 2);
  std::printf("pair: %d command lines, %d accepted, %d refused\n", kCases, accepted, refused);
}
