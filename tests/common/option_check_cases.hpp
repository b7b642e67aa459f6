// Tests of Options::Check() as tables: the defaults with one field changed, and the name the
// refusal must give (shared/STYLE.md: options check themselves; the message names the field).
#pragma once

#include <gtest/gtest.h>

#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include "plumbline/util/result.hpp"

namespace plumbline::check_test {

inline constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
inline constexpr double kInf = std::numeric_limits<double>::infinity();

// Check()'s message; empty when the options pass.
template <class Options>
std::string CheckMessage(const Options& options) {
  const Status s = options.Check();
  return s ? std::string() : s.error().message;
}

template <class Options>
struct BadValue {
  std::function<void(Options&)> change;  // applied to `start`
  std::string field;                     // the refusal names it, and the value it got
};

// Each change of `start` is refused with a message naming its field and the value.
template <class Options>
void ExpectEachRefused(const std::vector<BadValue<Options>>& cases, const Options& start = {}) {
  ASSERT_EQ(CheckMessage(start), "");
  for (const BadValue<Options>& c : cases) {
    Options o = start;
    c.change(o);
    const std::string message = CheckMessage(o);
    EXPECT_NE(message.find(c.field), std::string::npos)
        << "refusing " << c.field << ": '" << message << "'";
    EXPECT_NE(message.find("got "), std::string::npos) << "no value in '" << message << "'";
  }
}

// What a call that breaks a precondition says (the std::logic_error it throws); empty when it
// returns. For the algorithms without a message channel, whose bad options throw.
template <class Call>
std::string PreconditionMessage(Call&& call) {
  try {
    call();
  } catch (const std::logic_error& e) {
    return e.what();
  }
  return "";
}

}  // namespace plumbline::check_test
