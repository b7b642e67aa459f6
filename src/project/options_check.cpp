// ProjectSaveOptions::Check().
#include "plumbline/project/project.hpp"
#include "plumbline/util/option_rules.hpp"

namespace plumbline {

Status ProjectSaveOptions::Check() const {
  if (writer.empty()) return Error{"writer must name who saves (got an empty name)"};
  // -1 = never fail.
  return option_rules::CountAtLeast("fail_after_tables_for_test", fail_after_tables_for_test, -1);
}

}  // namespace plumbline
