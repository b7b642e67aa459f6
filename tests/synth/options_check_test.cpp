// The generator's options check themselves, and GenerateSite refuses options that fail.
#include <gtest/gtest.h>

#include <filesystem>

#include "../common/option_check_cases.hpp"
#include "plumbline/synth/renderer.hpp"
#include "plumbline/synth/site.hpp"

namespace plumbline {
namespace {

using namespace check_test;  // CheckMessage, ExpectEachRefused, kInf, kNan, ...

TEST(SynthOptionsCheck, DefaultsPass) {
  EXPECT_EQ(CheckMessage(RenderOptions{}), "");
  EXPECT_EQ(CheckMessage(SynthOptions{}), "");
}

TEST(SynthOptionsCheck, EachRuleRefusesABadValue) {
  ExpectEachRefused<RenderOptions>({
      {[](auto& o) { o.supersample = 0; }, "supersample"},
      {[](auto& o) { o.threads = -1; }, "threads"},
  });
  ExpectEachRefused<SynthOptions>({{[](auto& o) { o.threads = -2; }, "threads"}});
}

TEST(SynthOptionsCheck, GenerateSiteRefusesBadOptionsAndWritesNothing) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / "plumbline-never-generated";
  std::filesystem::remove_all(out);
  SynthOptions options;
  options.threads = -1;
  const auto report = GenerateSite(SiteConfig{}, out, options);
  ASSERT_FALSE(report.ok());
  EXPECT_EQ(report.error().message, "threads must be >= 0 (got -1)");
  EXPECT_FALSE(std::filesystem::exists(out));
}

}  // namespace
}  // namespace plumbline
