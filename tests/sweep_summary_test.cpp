#include "sweep_summary.h"

#include <cmath>
#include <fstream>

#include "atomic_file.h"
#include "run_status.h"
#include "sweep_test_folder.h"

namespace rolldem {
namespace {

// A run folder as a scene and the sweep leave it.
void make_run(const std::filesystem::path& folder, int exit_code) {
  std::filesystem::create_directories(folder);
  write_file_atomically(folder / "config.toml", "k_s = 1\n");
  write_file_atomically(folder / "load.csv",
                        "displacement,load,load_bottom,dissipated\n0.001,10,0,1\n0.002,30,0,2\n0.003,20,0,4\n");
  write_file_atomically(folder / "snapshot-1.0mm.csv", "id,x,effective_strain\n0,0,0.9\n1,0,0.9\n");
  write_file_atomically(folder / "snapshot-3.0mm.csv",
                        "id,x,effective_strain\n0,0,0.01\n1,0,0.2\n2,0,0.03\n3,0,0.5\n");
  write_run_status(folder, {exit_code, 7.25}, {"x"});
}

TEST(SweepSummary, PeakResidualDissipationAndBandOfTheLastSnapshot) {
  const TestFolder dir;
  make_run(dir.path() / "rolling=C,k_s=1e6", 0);
  const RunSummary s = summarize_run(dir.path() / "rolling=C,k_s=1e6", 0.1);
  EXPECT_EQ(s.point, (SweepPoint{{"rolling", "C"}, {"k_s", "1e6"}}));
  EXPECT_EQ(s.status, "ok");
  EXPECT_EQ(s.exit_code, 0);
  EXPECT_DOUBLE_EQ(s.peak_load, 30.0);
  EXPECT_DOUBLE_EQ(s.peak_displacement, 0.002);
  EXPECT_DOUBLE_EQ(s.residual_load, 20.0);
  EXPECT_DOUBLE_EQ(s.dissipated, 4.0);
  EXPECT_DOUBLE_EQ(s.band_snapshot, 0.003);
  EXPECT_DOUBLE_EQ(s.band_fraction, 0.5);  // 0.2 and 0.5 exceed 0.1
  EXPECT_DOUBLE_EQ(s.wall_seconds, 7.25);
}

TEST(SweepSummary, FolderWithoutResultsIsUnfinishedWithEmptyCells) {
  const TestFolder dir;
  std::filesystem::create_directories(dir.path() / "k_s=1");
  write_file_atomically(dir.path() / "k_s=1" / "config.toml", "k_s = 1\n");
  const RunSummary s = summarize_run(dir.path() / "k_s=1", 0.1);
  EXPECT_EQ(s.status, "unfinished");
  EXPECT_TRUE(std::isnan(s.peak_load));
  EXPECT_EQ(summary_csv({s}), "k_s,status,exit_code,peak_load,peak_displacement,residual_load,dissipated,"
                              "band_fraction,band_snapshot,wall_seconds,folder\n1,unfinished,,,,,,,,,\"\"\n");
}

TEST(SweepSummary, FindsRunFoldersAtAnyDepthAndOrdersRowsByValue) {
  const TestFolder dir;
  make_run(dir.path() / "machine-a" / "k_s=1e8", 0);
  make_run(dir.path() / "k_s=2e7", 2);
  make_run(dir.path() / "k_s=1e6", 0);
  std::filesystem::create_directories(dir.path() / "not-a-run");
  EXPECT_EQ(find_run_folders(dir.path()).size(), 3u);
  write_summary(dir.path(), 0.1);
  std::ifstream in(dir.path() / "summary.csv");
  std::string header, a, b, c, end;
  std::getline(in, header);
  std::getline(in, a);
  std::getline(in, b);
  std::getline(in, c);
  EXPECT_FALSE(std::getline(in, end));
  EXPECT_EQ(a.substr(0, 10), "1e6,ok,0,3");
  EXPECT_EQ(b.substr(0, 14), "2e7,failed,2,3");
  EXPECT_EQ(c.substr(0, 4), "1e8,");
  EXPECT_NE(c.find("\"machine-a/k_s=1e8\""), std::string::npos);
}

}  // namespace
}  // namespace rolldem
