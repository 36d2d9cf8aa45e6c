#include "config_file.h"

#include <fstream>

#include "contact_flags.h"
#include "sweep_test_folder.h"

namespace rolldem {
namespace {

TEST(ConfigFile, KeysAreFlagsWithoutDashesAndUnderscores) {
  EXPECT_EQ(config_key("--k-s"), "k_s");
  EXPECT_EQ(config_key("--rolling-eccentricity"), "rolling_eccentricity");
  EXPECT_EQ(flag_for_key("k_theta"), "--k-theta");
}

TEST(ConfigFile, NumbersAreWrittenToReadBackExactly) {
  for (double v : {0.1, 1e8, 1.0 / 3.0, 9.398e-7, 2.5e-310})
    EXPECT_EQ(std::strtod(exact_number(v).c_str(), nullptr), v) << exact_number(v);
  EXPECT_EQ(exact_number(0.5), "0.5");
}

// An executable's flags in miniature: numbers with a range, a choice, a list, a flag, --out.
struct Flags {
  CLI::App app{"test", "test-app"};
  double k_s = 1e8;
  int threads = 1;
  std::string rolling = "C";
  std::vector<double> snapshots;
  bool quiet = false;
  std::string out;
  ConfigFile config{declare()};

  CLI::App& declare() {
    app.add_option("--k-s", k_s)->check(finite_non_negative())->capture_default_str();
    app.add_option("--threads", threads)->check(CLI::Range(1, 64))->capture_default_str();
    app.add_option("--rolling", rolling)->check(CLI::IsMember({"none", "C"}))->capture_default_str();
    app.add_option("--snapshots", snapshots)->delimiter(',');
    app.add_flag("--quiet", quiet);
    app.add_option("--out", out);
    return app;
  }
  void parse(std::vector<std::string> args) {
    std::reverse(args.begin(), args.end());  // CLI11 takes them last first
    app.parse(args);
  }
};

std::string write(const TestFolder& dir, const std::string& text) {
  const std::filesystem::path path = dir.path() / "c.toml";
  std::ofstream(path) << text;
  return path.string();
}

std::string error_of(const std::string& toml) {
  const TestFolder dir;
  Flags f;
  try {
    f.parse({"--config", write(dir, toml)});
  } catch (const CLI::ParseError& e) {
    return e.what();
  }
  return "";
}

TEST(ConfigFile, FileSetsFlagsAndTheCommandLineWins) {
  const TestFolder dir;
  Flags f;
  f.parse({"--config", write(dir, "k_s = 1e6\nthreads = 4\nrolling = \"none\"\nsnapshots = [0.001, 0.002]\nquiet = true\n"),
           "--threads", "2"});
  EXPECT_EQ(f.k_s, 1e6);
  EXPECT_EQ(f.threads, 2);
  EXPECT_EQ(f.rolling, "none");
  EXPECT_EQ(f.snapshots, (std::vector<double>{0.001, 0.002}));
  EXPECT_TRUE(f.quiet);
}

TEST(ConfigFile, EffectiveConfigurationReadsBackToItself) {
  const TestFolder dir;
  Flags first;
  first.parse({"--k-s", "3e6", "--snapshots", "0.001,0.002", "--out", "somewhere"});
  first.config.resolve("--k-s", 5.0);      // given: stays as written
  first.config.resolve("--threads", 8.0);  // not given: the resolved value
  const std::string toml = first.config.effective();
  EXPECT_NE(toml.find("\nk_s = 3e6\nthreads = 8\nrolling = \"C\"\nsnapshots = [0.001, 0.002]\nquiet = false\n"),
            std::string::npos)
      << toml;
  EXPECT_EQ(toml.find("out"), std::string::npos) << "where a run goes is not part of it";
  Flags second;
  second.parse({"--config", write(dir, toml)});
  EXPECT_EQ(second.config.effective(), toml);
  EXPECT_EQ(second.threads, 8);
}

TEST(ConfigFile, UnknownKeysWrongTypesAndRangesAreErrorsNamingTheKey) {
  EXPECT_EQ(error_of("k_x = 1\n"),
            "--config: unknown key k_x (allowed keys: k_s, threads, rolling, snapshots, quiet)");
  EXPECT_EQ(error_of("k-s = 1\n").substr(0, 26), "--config: unknown key k-s ");
  EXPECT_EQ(error_of("k_s = -1\n"), "--config: key k_s: value -1 is out of range (allowed: a finite number >= 0)");
  EXPECT_EQ(error_of("k_s = \"abc\"\n"), "--config: key k_s: 'abc' is not a number (allowed: a finite number >= 0)");
  EXPECT_EQ(error_of("threads = 100\n"), "--config: key threads: Value 100 not in range 1 to 64");
  EXPECT_EQ(error_of("rolling = \"D\"\n"), "--config: key rolling: D not in {none,C}");
  EXPECT_EQ(error_of("quiet = 3\n"), "--config: key quiet: a flag (allowed: true or false)");
  EXPECT_EQ(error_of("out = \"x\"\n"),
            "--config: key out is not part of a configuration (allowed: give --out on the command line)");
  EXPECT_EQ(error_of("k_s = 1\nthreads = 2\nk_s = 2\n"), "--config: key k_s is given twice (allowed: once)");
  EXPECT_EQ(error_of("snapshots = [0.001]\nsnapshots = [0.002]\n"),
            "--config: key snapshots is given twice (allowed: once)");
  EXPECT_EQ(error_of("snapshots = [0.001,\n  0.002]\nk_s = 1\n"), "");
  EXPECT_EQ(error_of("[panel]\nk_s = 1\n"),
            "--config: section [panel]: a configuration has no sections (allowed: key = value lines)");
}

TEST(ConfigFile, ParseOrExitCodeReportsAConfigErrorOnOneLineWithCode2) {
  const TestFolder dir;
  Flags f;
  const std::string path = write(dir, "k_x = 1\n");
  std::vector<std::string> args{"test-app", "--config", path};
  std::vector<char*> argv;
  for (std::string& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStderr();
  EXPECT_EQ(parse_or_exit_code(f.app, static_cast<int>(argv.size()), argv.data()), 2);
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(err.substr(0, 46), "test-app: error: --config: unknown key k_x (al");
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1);
}

}  // namespace
}  // namespace rolldem
