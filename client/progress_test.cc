#include "client/progress.h"

#include <gtest/gtest.h>

#include <cstdio>
#include <string>
#include <thread>

namespace fleetslam {
namespace {

std::string Contents(std::FILE* f) {
  std::fflush(f);
  std::rewind(f);
  std::string text;
  for (int c; (c = std::fgetc(f)) != EOF;) text += static_cast<char>(c);
  return text;
}

TEST(ProgressTest, FullLine) {
  ProgressCounts c{12345, 40000, 12.3, 40.0};
  EXPECT_EQ(FormatProgressLine("replay", "", "messages", c, 5.0),
            "replay: 12,345/40,000 messages 30.9% | data 12.3/40.0 s | 2,469 messages/s | 2.5x real time | ETA 0:11");
}

TEST(ProgressTest, WhatIsUnknownIsLeftOut) {
  // No total: no percentage; the ETA from the data time when its span is known.
  EXPECT_EQ(FormatProgressLine("run", "", "messages", {1000, 0, 10.0, 40.0}, 2.0),
            "run: 1,000 messages | data 10.0/40.0 s | 500 messages/s | 5.0x real time | ETA 0:06");
  EXPECT_EQ(FormatProgressLine("run", "", "messages", {1000, 0, -1.0, -1.0}, 2.0),
            "run: 1,000 messages | 500 messages/s");
  // No rate or ETA from the first instant.
  EXPECT_EQ(FormatProgressLine("run", "", "messages", {10, 100, -1.0, -1.0}, 0.1), "run: 10/100 messages 10.0%");
  // Done: no ETA.
  EXPECT_EQ(FormatProgressLine("sim", "writing", "records", {100, 100, -1.0, -1.0}, 1.0),
            "sim: writing 100/100 records 100.0% | 100 records/s");
}

TEST(ProgressTest, PhaseAloneShowsTheElapsedTime) {
  EXPECT_EQ(FormatProgressLine("sim", "simulating urban-loop", "messages", {}, 75.4),
            "sim: simulating urban-loop 1:15");
}

TEST(ProgressTest, Durations) {
  EXPECT_EQ(FormatDuration(7.4), "0:07");
  EXPECT_EQ(FormatDuration(754), "12:34");
  EXPECT_EQ(FormatDuration(3723), "1:02:03");
  EXPECT_EQ(FormatDuration(-3), "0:00");
}

TEST(ProgressTest, RedrawnInPlaceAndEndedWithANewline) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressLine progress("replay", "messages", /*enabled=*/true, f);
    progress.Update({1, 10, -1.0, -1.0});  // drawn: the first
    progress.Update({2, 10, -1.0, -1.0});  // within the interval: not drawn
    progress.Finish();                     // the last counts, then a newline
    progress.Finish();                     // once
  }
  const std::string text = Contents(f);
  std::fclose(f);
  EXPECT_EQ(text, "\rreplay: 1/10 messages 10.0%\x1b[K\rreplay: 2/10 messages 20.0%\x1b[K\n");
}

TEST(ProgressTest, ErasedForAMessageAndWhenAbandoned) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressLine progress("dataset", "records", true, f);
    progress.Update({1, 0, -1.0, -1.0});
    ProgressLine::ClearForMessage();      // an error is about to be printed
    ProgressLine::ClearForMessage();      // nothing on screen any more
    progress.Update({2, 0, -1.0, -1.0});  // drawn again at once
  }                                       // no Finish (an early return): erased
  const std::string text = Contents(f);
  std::fclose(f);
  EXPECT_EQ(text, "\rdataset: 1 records\x1b[K\r\x1b[K\rdataset: 2 records\x1b[K\r\x1b[K");
}

TEST(ProgressTest, FollowRedrawsFromThePoll) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  std::atomic<uint64_t> done{0};
  {
    ProgressLine progress("run", "messages", true, f);
    progress.Follow([&] { return ProgressCounts{done.load(), 0, -1.0, -1.0}; });
    done = 5;  // drawn at once with 0, and again at the end
    progress.Finish();  // the final line from the poll
  }
  const std::string text = Contents(f);
  std::fclose(f);
  EXPECT_NE(text.find("run:"), text.rfind("run:")) << "redrawn: " << text;
  EXPECT_NE(text.find("\rrun: 5 messages\x1b[K\n"), std::string::npos) << text;
  EXPECT_EQ(text.back(), '\n');
}

TEST(ProgressTest, DisabledWritesNothing) {
  std::FILE* f = std::tmpfile();
  ASSERT_NE(f, nullptr);
  {
    ProgressLine progress("replay", "messages", /*enabled=*/false, f);
    progress.Follow();
    progress.Update({1, 10, -1.0, -1.0});
  }
  EXPECT_EQ(Contents(f), "");
  // A file is not a terminal; --json never shows progress.
  EXPECT_FALSE(ProgressLine::TerminalWanted(false, f));
  EXPECT_FALSE(ProgressLine::TerminalWanted(true, f));
  std::fclose(f);
}

}  // namespace
}  // namespace fleetslam
