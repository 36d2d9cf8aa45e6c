// StopSignals (stop_signal.h): while one lives, SIGINT and SIGTERM are recorded instead of
// ending the process; a new one starts with none recorded; the handlers before it come back.
#include "stop_signal.h"

#include <gtest/gtest.h>

#include <csignal>

using namespace rolldem;

namespace {

volatile std::sig_atomic_t g_previous_handler_saw = 0;
extern "C" void previous_handler(int signal) { g_previous_handler_saw = signal; }

}  // namespace

TEST(StopSignals, RecordsSigintAndSigtermAndStartsWithNone) {
  {
    StopSignals stop;
    EXPECT_EQ(stop.requested(), 0);
    ASSERT_EQ(std::raise(SIGTERM), 0);  // would end the test binary without the handler
    EXPECT_EQ(stop.requested(), SIGTERM);
  }
  StopSignals again;
  EXPECT_EQ(again.requested(), 0) << "a new StopSignals forgets the last one's signal";
  ASSERT_EQ(std::raise(SIGINT), 0);
  EXPECT_EQ(again.requested(), SIGINT);
}

TEST(StopSignals, PutsBackTheHandlersItReplaced) {
  struct sigaction mine = {}, saved_int = {}, saved_term = {};
  mine.sa_handler = previous_handler;
  sigemptyset(&mine.sa_mask);
  ASSERT_EQ(sigaction(SIGINT, &mine, &saved_int), 0);
  ASSERT_EQ(sigaction(SIGTERM, &mine, &saved_term), 0);
  {
    StopSignals stop;
    ASSERT_EQ(std::raise(SIGINT), 0);
    EXPECT_EQ(g_previous_handler_saw, 0) << "the previous handler ran while StopSignals lived";
  }
  ASSERT_EQ(std::raise(SIGINT), 0);
  EXPECT_EQ(g_previous_handler_saw, SIGINT);
  ASSERT_EQ(std::raise(SIGTERM), 0);
  EXPECT_EQ(g_previous_handler_saw, SIGTERM);
  sigaction(SIGINT, &saved_int, nullptr);
  sigaction(SIGTERM, &saved_term, nullptr);
}

TEST(StopSignals, NamesTheSignal) {
  EXPECT_STREQ(signal_name(SIGINT), "SIGINT");
  EXPECT_STREQ(signal_name(SIGTERM), "SIGTERM");
  EXPECT_STREQ(signal_name(SIGHUP), "a signal");
}
