// plumbline-app: the inspection workstation window (docs/workstation.md).
#include <cstdio>
#include <string>
#include <vector>

#include "app.hpp"
#include "app_options.hpp"

int main(int argc, char** argv) {
  using namespace plumbline::app;
  const std::vector<std::string> args(argv + 1, argv + argc);
  const plumbline::Result<AppOptions> options = ParseAppOptions(args);
  if (!options.ok()) {
    std::fprintf(stderr, "plumbline-app: %s\n%s", options.error().message.c_str(), AppUsage());
    return 2;
  }
  if (options->help) {
    std::fputs(AppUsage(), stdout);
    return 0;
  }
  return RunApp(*options);
}
