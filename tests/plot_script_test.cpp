// The scenes' picture step (plot_script.h): tools/plot_scene.py run on a folder as a scene
// leaves it draws the load chart and the three field maps; a script that fails is a warning.
#include "plot_script.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "atomic_file.h"
#include "test_files.h"

using namespace rolldem;
using ::testing::internal::CaptureStderr;
using ::testing::internal::GetCapturedStderr;

TEST(RunPlotScript, DrawsALoadChartAndThreeMapsPerSnapshot) {
  const std::filesystem::path dir = testing_support::fresh_test_folder("plot_script");
  write_file_atomically(dir / "load.csv", "displacement,load\n0,0\n0.001,2000\n0.002,3500\n");
  // Nine grains of a block and one thrown out, its strain and rotation decades above theirs
  // (the logarithmic scales), in snapshot-*.csv's columns.
  std::string snapshot =
      "id,x,y,r,theta,omega,effective_strain,volumetric_strain,rotation,displacement\n";
  for (int i = 0; i < 9; ++i)
    snapshot += std::to_string(i) + "," + std::to_string(0.01 * (i % 3)) + "," +
                std::to_string(0.01 * (i / 3)) + ",0.005,0,0," + std::to_string(0.01 + 0.001 * i) +
                ",-0.002," + std::to_string(1e-3 * (i - 4)) + ",0.001\n";
  snapshot += "9,2.0,0.5,0.005,40,3,35.0,12.0,40.0,2.0\n";
  write_file_atomically(dir / "snapshot-1.0mm.csv", snapshot);
  CaptureStderr();
  const bool drawn = run_plot_script("plot_scene.py", {dir.string()}, "plot_script_test");
  const std::string err = GetCapturedStderr();
  ASSERT_TRUE(drawn) << err;
  for (const char* png : {"load.png", "effective-strain-1.0mm.png", "volumetric-strain-1.0mm.png",
                          "rotation-1.0mm.png"}) {
    EXPECT_TRUE(std::filesystem::exists(dir / png)) << png;
    EXPECT_GT(std::filesystem::file_size(dir / png), 1000u) << png;
  }
}

TEST(RunPlotScript, AFailingScriptIsAWarningNotAnError) {
  CaptureStderr();
  const bool drawn = run_plot_script("no_such_script.py", {"x"}, "plot_script_test");
  const std::string err = GetCapturedStderr();
  EXPECT_FALSE(drawn);
  EXPECT_NE(err.find("plot_script_test: warning: pictures not drawn ("), std::string::npos) << err;
  EXPECT_NE(err.find("no_such_script.py' 'x' failed)"), std::string::npos) << err;
}
