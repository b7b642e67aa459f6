// Texturing time of a registered project (issue 7, item 6: the paper site under 30 s on 2 cores).
//   texture_benchmark PROJECT [--benchmark_repetitions=3 ...]
// or with PLUMBLINE_TEXTURE_PROJECT set. Not in ctest: it needs a generated site.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

#include "plumbline/texture/texture.hpp"

namespace {

std::string g_project;

void BM_Texture(benchmark::State& state, plumbline::TextureMethod method) {
  auto db = plumbline::SpatialDatabase::Open(g_project);
  if (!db) {
    state.SkipWithError(db.error().message.c_str());
    return;
  }
  plumbline::TextureOptions options;
  options.method = method;
  options.threads = static_cast<int>(state.range(0));
  for (auto _ : state) {
    plumbline::TextureReport report;
    auto model = plumbline::TextureRegion(**db, options, &report);
    if (!model) {
      state.SkipWithError(model.error().message.c_str());
      return;
    }
    state.counters["planes"] = static_cast<double>(report.planes.size());
    state.counters["atlas_mpx"] = model->atlas_width * double(model->atlas_height) / 1e6;
    benchmark::DoNotOptimize(model->atlas_rgb.data());
  }
}

}  // namespace

BENCHMARK_CAPTURE(BM_Texture, Ortho, plumbline::TextureMethod::kOrtho)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_Texture, Paper, plumbline::TextureMethod::kPaper)
    ->Arg(2)
    ->ArgName("threads")
    ->Unit(benchmark::kSecond)
    ->Iterations(1)
    ->UseRealTime();

int main(int argc, char** argv) {
  // The project is the first argument that is not a --benchmark flag.
  for (int i = 1; i < argc; ++i)
    if (std::strncmp(argv[i], "--", 2) != 0) {
      g_project = argv[i];
      for (int j = i; j + 1 < argc; ++j) argv[j] = argv[j + 1];
      --argc;
      break;
    }
  if (g_project.empty())
    if (const char* env = std::getenv("PLUMBLINE_TEXTURE_PROJECT")) g_project = env;
  if (g_project.empty()) {
    std::fprintf(
        stderr,
        "usage: texture_benchmark PROJECT [--benchmark_...] (or PLUMBLINE_TEXTURE_PROJECT)\n");
    return 1;
  }
  benchmark::Initialize(&argc, argv);
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
