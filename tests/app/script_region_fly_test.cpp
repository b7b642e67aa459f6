// The region, texturing and fly-through script commands (src/app/script_region_fly.hpp) and the
// hold of the fly-through's keys (script_input.hpp) parse with their numbers and words, and
// nonsense fails before the window opens, naming the line.
#include "script_region_fly.hpp"

#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include "script.hpp"
#include "script_input.hpp"

namespace plumbline::app {
namespace {

TEST(ScriptRegionFly, ParsesTheCommands) {
  const Result<std::vector<ScriptCommand>> r = ParseScript(
      "region_click IfcWindow_S1-01 with spaces\n"
      "region_box 400 100 700 300 remove\n"
      "region_clear\n"
      "texture 0.02 ortho\n"
      "texture\n"
      "fly_dt 0.05\n"
      "fly_speed 1.5\n"
      "fly_to 1 2.5 -3 90 -10\n"
      "hold w,d 12\n",
      "s.txt");
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_EQ(r->size(), 9u);
  EXPECT_EQ((*r)[0].args, std::vector<std::string>{"IfcWindow_S1-01 with spaces"});
  EXPECT_EQ((*r)[1].numbers, (std::vector<double>{400, 100, 700, 300}));
  EXPECT_EQ((*r)[1].args, std::vector<std::string>{"remove"});
  EXPECT_EQ((*r)[3].numbers, std::vector<double>{0.02});
  EXPECT_TRUE((*r)[4].numbers.empty());
  EXPECT_EQ((*r)[7].numbers, (std::vector<double>{1, 2.5, -3, 90, -10}));
  EXPECT_EQ((*r)[8].numbers, std::vector<double>{12});
  EXPECT_EQ(ParseHoldKeys((*r)[8].args[0]), (std::vector<int>{GLFW_KEY_W, GLFW_KEY_D}));
  EXPECT_EQ(ParseHoldKeys("space,plus,minus,7"),
            (std::vector<int>{GLFW_KEY_SPACE, GLFW_KEY_EQUAL, GLFW_KEY_MINUS, GLFW_KEY_7}));
  EXPECT_TRUE(ParseHoldKeys("w,shift").empty());
}

TEST(ScriptRegionFly, NonsenseFailsNamingTheLine) {
  const std::pair<const char*, const char*> cases[] = {
      {"region_box 1 2 3 4 add\n", "'add' is not 'remove'"},
      {"region_box 1 2 3\n", "wrong arguments"},
      {"texture 5\n", "texel size"},
      {"texture 0.01 fancy\n", "method 'fancy'"},
      {"fly_dt -0.1\n", "fly_dt"},
      {"fly_speed 0\n", "fly_speed"},
      {"fly_to 0 0 0 0 95\n", "pitch"},
      {"fly_to 0 0 0 0\n", "wrong arguments"},
      {"hold w 0\n", "whole number"},
      {"hold w 2.5\n", "whole number"},
      {"hold ctrl 3\n", "unknown key"},
      {"hold w\n", "wrong arguments"},
  };
  for (const auto& [text, why] : cases) {
    const Result<std::vector<ScriptCommand>> r =
        ParseScript(std::string("wait_idle\n") + text, "s.txt");
    ASSERT_FALSE(r.ok()) << text;
    EXPECT_NE(r.error().message.find("s.txt:2: "), std::string::npos) << r.error().message;
    EXPECT_NE(r.error().message.find(why), std::string::npos) << r.error().message;
  }
}

}  // namespace
}  // namespace plumbline::app
