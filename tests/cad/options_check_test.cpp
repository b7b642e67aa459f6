// CadLoadOptions check themselves, and LoadCadModel refuses options that fail.
#include <gtest/gtest.h>

#include "../common/option_check_cases.hpp"
#include "plumbline/cad/cad_io.hpp"

namespace plumbline {
namespace {

using namespace check_test;  // CheckMessage, ExpectEachRefused, kInf, kNan, ...

TEST(CadLoadOptionsCheck, DefaultsAndAUnitPass) {
  EXPECT_EQ(CheckMessage(CadLoadOptions{}), "");
  EXPECT_EQ(CheckMessage(CadLoadOptions{.metres_per_unit = 0.001}), "");  // millimetres
}

TEST(CadLoadOptionsCheck, ABadUnitIsRefusedAndLoadingThrows) {
  ExpectEachRefused<CadLoadOptions>({
      {[](auto& o) { o.metres_per_unit = -0.001; }, "metres_per_unit"},
      {[](auto& o) { o.metres_per_unit = kInf; }, "metres_per_unit"},
  });
  // A precondition, as it was before Check(): checked before the file is looked at.
  const std::string thrown = check_test::PreconditionMessage(
      [] { (void)LoadCadModel("no-such-model.ifc", CadLoadOptions{.metres_per_unit = -1}); });
  EXPECT_NE(thrown.find("metres_per_unit must be >= 0 (got -1)"), std::string::npos) << thrown;
}

}  // namespace
}  // namespace plumbline
