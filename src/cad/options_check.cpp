// CadLoadOptions::Check() (VisibilityOptions::Check lives in visibility.cpp).
#include "plumbline/cad/cad_io.hpp"
#include "plumbline/util/option_rules.hpp"

namespace plumbline {

Status CadLoadOptions::Check() const {
  // 0: the file's unit metadata, else metres.
  if (Status unit = option_rules::NotNegative("metres_per_unit", metres_per_unit); !unit.ok())
    return unit;
  return option_rules::Positive("read_timeout_s", read_timeout_s);
}

}  // namespace plumbline
