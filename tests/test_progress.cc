// app/cli/progress.h: a bar redrawn in place on a terminal, plain lines (one
// per completed tenth and the last) otherwise, nothing when quiet.
#include <cstdio>
#include <string>

#include <gtest/gtest.h>

#include "progress.h"

namespace robocal::cli {
namespace {

// What `steps` Step() calls (and one Line in the middle) print in `mode`.
std::string Output(Progress::Mode mode, int total, int steps) {
  std::FILE* file = std::tmpfile();
  {
    Progress progress("work", total, mode, file);
    for (int k = 0; k < steps; ++k) {
      progress.Step();
      if (k == steps / 2) progress.Line("message");
    }
  }
  std::rewind(file);
  std::string text;
  for (int c = std::fgetc(file); c != EOF; c = std::fgetc(file)) text += static_cast<char>(c);
  std::fclose(file);
  return text;
}

int Count(const std::string& text, const std::string& what) {
  int count = 0;
  for (size_t at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) ++count;
  return count;
}

TEST(Progress, PlainLinesOncePerTenthAndTheLast) {
  const std::string text = Output(Progress::Mode::kLines, 100, 100);
  EXPECT_EQ(Count(text, "\r"), 0);
  EXPECT_EQ(Count(text, "work: "), 10);  // 10 %, 20 %, ..., 100 %
  EXPECT_NE(text.find("work: 100/100 (100 %)\n"), std::string::npos);
  EXPECT_NE(text.find("message\n"), std::string::npos);
  EXPECT_EQ(Count(Output(Progress::Mode::kLines, 3, 3), "work: "), 3);
}

TEST(Progress, BarIsRedrawnInPlaceAndEndsWithANewline) {
  const std::string text = Output(Progress::Mode::kBar, 4, 4);
  EXPECT_GE(Count(text, "\rwork ["), 4);
  EXPECT_NE(text.find("] 4/4\n"), std::string::npos);
  EXPECT_NE(text.find("message\n"), std::string::npos);
  EXPECT_EQ(text.back(), '\n');
  // An unfinished bar still ends its line when it goes out of scope.
  EXPECT_EQ(Output(Progress::Mode::kBar, 10, 3).back(), '\n');
}

TEST(Progress, QuietPrintsNothing) {
  EXPECT_EQ(Output(Progress::Mode::kQuiet, 10, 10), "");
}

TEST(Progress, NotATerminalMeansPlainLines) {
  std::FILE* file = std::tmpfile();
  {
    Progress progress("work", 1, false, file);
    EXPECT_EQ(progress.mode(), Progress::Mode::kLines);
    Progress quiet("work", 1, true, file);
    EXPECT_EQ(quiet.mode(), Progress::Mode::kQuiet);
  }
  std::fclose(file);
}

}  // namespace
}  // namespace robocal::cli
