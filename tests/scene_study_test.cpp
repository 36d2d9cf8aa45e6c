// The scene study's measures (tools/study/scene_study.h) on curves and fields with known
// errors, its flag merging, and the matrices' contract (reference first, default second).
#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "scene_study.h"

using namespace rolldem;

TEST(SceneStudyLoadError, IsZeroForTheSameCurveAndTheScaleForAScaledOne) {
  const LoadCurve reference{{0.0, 1.0, 2.0, 3.0}, {0.0, 10.0, 20.0, 15.0}};
  EXPECT_EQ(load_curve_error(reference, reference), 0.0);
  LoadCurve scaled = reference;
  for (double& f : scaled.load) f *= 1.1;
  EXPECT_NEAR(load_curve_error(scaled, reference), 0.1, 1e-12);
}

TEST(SceneStudyLoadError, InterpolatesTheRunOnTheReferenceRowsWithinTheCommonRange) {
  // The run is the same straight line sampled at other points and ending earlier: no error.
  const LoadCurve reference{{0.0, 1.0, 2.0, 3.0, 4.0}, {0.0, 2.0, 4.0, 6.0, 8.0}};
  const LoadCurve run{{0.0, 0.5, 1.5, 2.5}, {0.0, 1.0, 3.0, 5.0}};
  EXPECT_NEAR(load_curve_error(run, reference), 0.0, 1e-15);
  // Off by 1 N at every common row (u = 0, 1, 2): sqrt(3 / (0 + 4 + 16)).
  const LoadCurve shifted{{0.0, 2.0}, {1.0, 5.0}};
  EXPECT_NEAR(load_curve_error(shifted, reference), std::sqrt(3.0 / 20.0), 1e-12);
  EXPECT_TRUE(std::isnan(load_curve_error(LoadCurve{}, reference)));
}

TEST(SceneStudyPeak, IsTheFirstLargestLoad) {
  const Peak p = peak_of({{0.0, 1.0, 2.0, 3.0}, {1.0, 5.0, 5.0, 2.0}});
  EXPECT_EQ(p.load, 5.0);
  EXPECT_EQ(p.displacement, 1.0);
}

TEST(SceneStudyFieldError, IsTheRelativeL2Norm) {
  EXPECT_NEAR(field_error({1.0, 2.0, 2.0}, {1.0, 2.0, 3.0}), std::sqrt(1.0 / 14.0), 1e-15);
  EXPECT_TRUE(std::isnan(field_error({1.0}, {1.0, 2.0})));
}

TEST(SceneStudyJson, ReadsANumberFieldOrNaN) {
  const std::string json = "{\n  \"dt\": 9.3976e-07,\n  \"steps\": 127693,\n  \"scene\": \"x\"\n}";
  EXPECT_EQ(json_number_field(json, "dt"), 9.3976e-07);
  EXPECT_EQ(json_number_field(json, "steps"), 127693.0);
  EXPECT_TRUE(std::isnan(json_number_field(json, "scene")));
  EXPECT_TRUE(std::isnan(json_number_field(json, "absent")));
}

TEST(SceneStudyFlags, ARunsOwnFlagReplacesTheBaseFlag) {
  StudyMatrix m;
  m.base_flags = {"--threads", "1", "--no-pictures", "--until", "0.006"};
  const StudyRun run{"panel", "threads", "2", {"--threads", "2"}, true};
  EXPECT_EQ(study_run_flags(m, run),
            (std::vector<std::string>{"--no-pictures", "--until", "0.006", "--threads", "2"}));
  const StudyRun plain{"panel", "default", "", {}, false};
  EXPECT_EQ(study_run_flags(m, plain), m.base_flags);
}

TEST(SceneStudyMatrix, StartsWithTheReferencesAndTheDefaultAndNamesEveryRunOnce) {
  for (const StudyMatrix& m : {panel_study_matrix(false), panel_study_matrix(true),
                               slope_study_matrix(false), slope_study_matrix(true)}) {
    ASSERT_GE(m.runs.size(), 3u);
    EXPECT_EQ(m.runs[0].knob, "reference");
    EXPECT_EQ(m.runs[1].knob, "default");
    EXPECT_TRUE(m.runs[1].flags.empty());
    EXPECT_EQ(m.runs[2].label(), "quality=reference");
    std::set<std::string> labels;
    for (const StudyRun& r : m.runs) EXPECT_TRUE(labels.insert(r.label()).second) << r.label();
  }
}

TEST(SceneStudyMatrix, RestrictedKeepsTheThreeComparisonRunsAndTheKnobsAsked) {
  const StudyMatrix all = panel_study_matrix(true);
  const StudyMatrix some = restricted_to(all, {"rate"});
  ASSERT_GE(some.runs.size(), 4u);
  for (std::size_t i = 0; i < 3; ++i) EXPECT_EQ(some.runs[i].label(), all.runs[i].label());
  for (std::size_t i = 3; i < some.runs.size(); ++i) EXPECT_EQ(some.runs[i].knob, "rate");
}
