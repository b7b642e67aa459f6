// CadLoadOptions::Check() (VisibilityOptions::Check lives in visibility.cpp).
#include "plumbline/cad/cad_io.hpp"
#include "plumbline/util/option_rules.hpp"

namespace plumbline {

Status CadLoadOptions::Check() const {
  // 0: the file's unit metadata, else metres.
  return option_rules::NotNegative("metres_per_unit", metres_per_unit);
}

}  // namespace plumbline
