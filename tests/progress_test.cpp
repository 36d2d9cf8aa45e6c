// The progress line of a long run (progress.h): what it draws on stderr, and when.
#include "progress.h"

#include <gtest/gtest.h>

#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

using namespace rolldem;
using ::testing::internal::CaptureStderr;
using ::testing::internal::GetCapturedStderr;

TEST(ProgressMeter, DisabledDrawsNothing) {
  CaptureStderr();
  ProgressMeter meter("steps", false);
  meter.update(0.5, 100);
  meter.finish();
  EXPECT_EQ(GetCapturedStderr(), "");
}

TEST(ProgressMeter, PercentRateAndTimeLeftAtMostFourTimesASecond) {
  CaptureStderr();
  ProgressMeter meter("steps", true);
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  meter.update(0.25, 1000);  // 1000 steps in ~0.1 s: ~10000 steps/s, 3 x 0.1 s = ~0.3 s left
  meter.update(0.5, 2000);   // within 250 ms of the last line: not drawn
  meter.finish();
  const std::string out = GetCapturedStderr();
  double percent = 0.0, rate = 0.0, left = 0.0;
  char unit[16] = "";
  ASSERT_EQ(
      std::sscanf(out.c_str(), "\r%lf%% %lf %15[a-z]/s %lf s left", &percent, &rate, unit, &left),
      4)
      << out;
  EXPECT_EQ(percent, 25.0);
  EXPECT_STREQ(unit, "steps");
  // 1000 over the time since the meter began: at least the 0.1 s slept, under 5 s unless the
  // host stalls.
  EXPECT_GE(rate, 200.0);
  EXPECT_LE(rate, 10000.0);
  EXPECT_GE(left, 0.0);  // %.0f of 3 x the elapsed time: 1 unless the host stalls
  EXPECT_LE(left, 30.0);
  EXPECT_EQ(out.find("50.0%"), std::string::npos) << "the second update came too soon";
  EXPECT_EQ(out.back(), '\n') << "finish ends the line";
}

TEST(ProgressMeter, NoTimeLeftBeforeAnyProgress) {
  CaptureStderr();
  ProgressMeter meter("steps", true);
  meter.update(0.0, 0);
  meter.finish();
  const std::string out = GetCapturedStderr();
  EXPECT_NE(out.find("  0.0%"), std::string::npos) << out;
  EXPECT_NE(out.find("time left unknown"), std::string::npos) << out;
  EXPECT_EQ(out.find("s left"), std::string::npos) << out;
}
