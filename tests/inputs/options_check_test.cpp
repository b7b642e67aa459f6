// The inputs module's options check themselves, and its functions refuse options that fail.
#include <gtest/gtest.h>

#include "../common/option_check_cases.hpp"
#include "plumbline/inputs/colmap_mapper.hpp"
#include "plumbline/inputs/project_inputs.hpp"
#include "plumbline/inputs/subprocess.hpp"
#include "plumbline/inputs/video_frames.hpp"

namespace plumbline {
namespace {

using namespace check_test;  // CheckMessage, ExpectEachRefused, kInf, kNan, ...

SubprocessOptions RunTrue() {
  SubprocessOptions o;
  o.argv = {"true"};
  return o;
}

TEST(InputsOptionsCheck, DefaultsPass) {
  EXPECT_EQ(CheckMessage(InputCheckOptions{}), "");
  EXPECT_EQ(CheckMessage(ColmapOptions{}), "");
  EXPECT_EQ(CheckMessage(VideoFramesOptions{}), "");
  EXPECT_EQ(CheckMessage(RunTrue()), "");
  // A subprocess has no default program.
  EXPECT_EQ(CheckMessage(SubprocessOptions{}), "argv must name the program (it is empty)");
}

TEST(InputsOptionsCheck, EachRuleRefusesABadValue) {
  InputCheckOptions list;
  list.list_missing = -1;
  EXPECT_EQ(CheckMessage(list), "list_missing must be >= 0 (got -1)");
  ExpectEachRefused<SubprocessOptions>(
      {
          {[](auto& o) { o.poll_ms = 0; }, "poll_ms"},
          {[](auto& o) { o.kill_after_ms = -1; }, "kill_after_ms"},
      },
      RunTrue());
  SubprocessOptions unnamed = RunTrue();
  unnamed.argv[0].clear();
  EXPECT_EQ(CheckMessage(unnamed), "argv[0] must not be empty");
}

TEST(InputsOptionsCheck, TheFunctionsRefuseBadOptionsWithTheMessage) {
  InputCheckOptions list;
  list.list_missing = -5;
  const Status s = CheckImagesAgainstMap(SlamMap{}, "no-such-images", list);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, "list_missing must be >= 0 (got -5)");

  // RunSubprocess has no message channel for its caller's mistakes: they throw, naming the field.
  SubprocessOptions busy = RunTrue();
  busy.poll_ms = -1;
  const std::string thrown = check_test::PreconditionMessage([&] { (void)RunSubprocess(busy); });
  EXPECT_NE(thrown.find("poll_ms must be >= 1 (got -1)"), std::string::npos) << thrown;
}

}  // namespace
}  // namespace plumbline
