// ProjectSaveOptions check themselves, and SaveProject refuses options that fail.
#include <gtest/gtest.h>

#include "../common/option_check_cases.hpp"
#include "plumbline/project/project.hpp"
#include "project_test_util.hpp"

namespace plumbline {
namespace {

using check_test::CheckMessage;

TEST(ProjectSaveOptionsCheck, DefaultsAndTheTestHookPass) {
  EXPECT_EQ(CheckMessage(ProjectSaveOptions{}), "");
  EXPECT_EQ(CheckMessage(ProjectSaveOptions{.fail_after_tables_for_test = 3}), "");
}

TEST(ProjectSaveOptionsCheck, SaveProjectRefusesBadOptionsAndWritesNothing) {
  const ProjectSaveOptions bad{.fail_after_tables_for_test = -2};
  EXPECT_EQ(CheckMessage(bad), "fail_after_tables_for_test must be >= -1 (got -2)");
  test::ScratchDir dir;
  const Status s = SaveProject(test::MakeSyntheticProject(5, false), dir / "x.plumbline", bad);
  ASSERT_FALSE(s.ok());
  EXPECT_EQ(s.error().message, CheckMessage(bad));
  EXPECT_TRUE(dir.Entries().empty());
}

TEST(ProjectSaveOptionsCheck, AWriterWithoutANameIsRefused) {
  EXPECT_EQ(CheckMessage(ProjectSaveOptions{.writer = ""}),
            "writer must name who saves (got an empty name)");
}

}  // namespace
}  // namespace plumbline
