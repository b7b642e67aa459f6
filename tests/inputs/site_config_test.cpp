#include "plumbline/inputs/site_config.hpp"

#include <gtest/gtest.h>

namespace plumbline {
namespace {

TEST(SiteConfig, PresetsLoadAndValidate) {
  for (const char* name : {"tiny", "sample", "paper", "large"}) {
    auto c = LoadSiteConfig(name, {});
    ASSERT_TRUE(c.ok()) << c.error().message;
    EXPECT_EQ(c->name, name);
    EXPECT_EQ(ValidateSiteConfig(*c), "") << name;
  }
  auto paper = LoadSiteConfig("paper", {});
  EXPECT_EQ(paper->image_width, 1920);
  EXPECT_EQ(paper->image_height, 1080);
  EXPECT_DOUBLE_EQ(paper->window_design_width_m, 1.8288);
  EXPECT_DOUBLE_EQ(paper->window_asbuilt_width_m, 2.01168);
  // Issue 16's site: 12 storeys, all four facades, 4K keyframes.
  auto large = LoadSiteConfig("large", {});
  EXPECT_EQ(large->storeys, 12);
  EXPECT_EQ(large->image_width, 3840);
  EXPECT_EQ(large->image_height, 2160);
  EXPECT_EQ(large->flight_facades.size(), 4u);
}

TEST(SiteConfig, SetOverridesTypedValuesAndStrings) {
  auto c = LoadSiteConfig(
      "tiny", {"seed=99", "map_noise=0.004", "name=other", "flight_facades=[\"east\"]"});
  ASSERT_TRUE(c.ok()) << c.error().message;
  EXPECT_EQ(c->seed, 99u);
  EXPECT_DOUBLE_EQ(c->map_noise, 0.004);
  EXPECT_EQ(c->name, "other");
  ASSERT_EQ(c->flight_facades.size(), 1u);
  EXPECT_EQ(c->flight_facades[0], "east");
}

TEST(SiteConfig, ErrorsNameTheKey) {
  auto unknown = LoadSiteConfig("tiny", {"no_such_key=1"});
  ASSERT_FALSE(unknown.ok());
  EXPECT_NE(unknown.error().message.find("no_such_key"), std::string::npos);
  auto wrong_type = LoadSiteConfig("tiny", {"storeys=\"three\""});
  ASSERT_FALSE(wrong_type.ok());
  EXPECT_NE(wrong_type.error().message.find("storeys"), std::string::npos);
  auto bad_form = LoadSiteConfig("tiny", {"storeys"});
  EXPECT_FALSE(bad_form.ok());
  auto missing = LoadSiteConfig("no-such-preset", {});
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().message.find("no-such-preset"), std::string::npos);
  auto malformed = ParseSiteConfig("{\"seed\": 1,", "x.json");
  ASSERT_FALSE(malformed.ok());
  EXPECT_NE(malformed.error().message.find("x.json"), std::string::npos);
}

TEST(SiteConfig, ValidationCatchesImpossibleBuildings) {
  auto c = LoadSiteConfig("tiny", {"bay_width_m=2.0"});
  ASSERT_TRUE(c.ok());
  EXPECT_NE(ValidateSiteConfig(*c).find("columns"), std::string::npos);
  c = LoadSiteConfig("tiny", {"flight_facades=[\"up\"]"});
  EXPECT_NE(ValidateSiteConfig(*c).find("facade"), std::string::npos);
  c = LoadSiteConfig("tiny", {"pass_height_m=[1.0]"});
  EXPECT_NE(ValidateSiteConfig(*c), "");
}

TEST(SiteConfig, JsonRoundTrip) {
  auto c = LoadSiteConfig("paper", {"seed=5"});
  ASSERT_TRUE(c.ok());
  auto back = ParseSiteConfig(SiteConfigToJson(*c), "round-trip");
  ASSERT_TRUE(back.ok()) << back.error().message;
  EXPECT_EQ(SiteConfigToJson(*back), SiteConfigToJson(*c));
}

}  // namespace
}  // namespace plumbline

namespace plumbline {
namespace {

// Found by fuzzing (tests/fuzz/corpus/synth_config/number-overflow-crash): a number too large for
// a double made nlohmann's parser throw out_of_range, which escaped and ended the program.
TEST(SiteConfig, ANumberTooLargeIsAMessageNotACrash) {
  const Result<SiteConfig> c =
      ParseSiteConfig("{\"storeys\": 1" + std::string(400, '0') + "}", "c.json");
  ASSERT_FALSE(c.ok());
  EXPECT_NE(c.error().message.find("c.json: not valid JSON"), std::string::npos)
      << c.error().message;
}

}  // namespace
}  // namespace plumbline
