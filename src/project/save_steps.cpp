#include "save_steps.hpp"

#include <signal.h>

#include <charconv>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace plumbline::save_steps {

Counter::Counter() {
  const char* value = std::getenv("PLUMBLINE_KILL_SAVE_AT");
  if (!value) return;
  if (!std::strcmp(value, "count")) {
    counting_ = true;
    return;
  }
  const char* end = value + std::strlen(value);
  std::int64_t n = 0;
  if (std::from_chars(value, end, n).ptr == end && n > 0) kill_at_ = n;
}

void Counter::Step() {
  ++steps_;
  if (kill_at_ != 0 && steps_ == kill_at_) ::raise(SIGKILL);
}

void Counter::Finish() const {
  if (counting_) std::fprintf(stderr, "plumbline: save steps: %lld\n", (long long)steps_);
}

int Counter::OnProgress(void* context) {
  static_cast<Counter*>(context)->Step();
  return 0;
}

}  // namespace plumbline::save_steps
