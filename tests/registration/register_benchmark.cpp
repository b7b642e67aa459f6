// Google Benchmark of the whole registration (P3P, NCC, triangulation, Horn, refinement) on a
// generated site, with the CAD model, map and BVH loaded once outside the timed loop; image
// decoding of the two keyframes is inside (it is part of registering).
//
//   build/tests/registration/register_benchmark --site DIR [benchmark flags]
//   e.g. --site build/sites/paper --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cstring>
#include <iostream>
#include <memory>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/registration/register.hpp"
#include "plumbline/slam/map_io.hpp"

namespace {

using namespace plumbline;

struct Loaded {
  Site site;
  SlamMap map;
  CadModel cad;
  std::unique_ptr<RayCaster> scene;
  RegistrationClicks clicks;
};
Loaded* g_site = nullptr;

RegistrationInput Input() {
  RegistrationInput in;
  in.map = &g_site->map;
  in.cad = g_site->scene.get();
  in.images_dir = g_site->site.images_dir;
  in.clicks = g_site->clicks;
  return in;
}

void BM_RegisterRefined(benchmark::State& state) {
  RegistrationOptions o;
  o.method = "refined";
  for (auto _ : state) {
    const RegistrationReport r = RegisterMap(Input(), o);
    if (!r.success) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.cad_from_map.scale);
  }
}
BENCHMARK(BM_RegisterRefined)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RegisterPaper(benchmark::State& state) {
  RegistrationOptions o;
  o.method = "paper";
  for (auto _ : state) {
    const RegistrationReport r = RegisterMap(Input(), o);
    if (!r.success) state.SkipWithError(r.message.c_str());
    benchmark::DoNotOptimize(r.cad_from_map.scale);
  }
}
BENCHMARK(BM_RegisterPaper)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

int main(int argc, char** argv) {
  std::string site_dir;
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--site") && i + 1 < argc)
      site_dir = argv[++i];
    else
      rest.push_back(argv[i]);
  }
  if (site_dir.empty()) {
    std::cerr << "usage: register_benchmark --site DIR [benchmark flags]\n";
    return 1;
  }
  auto site = LoadSite(site_dir);
  if (!site) return std::cerr << site.error().message << "\n", 2;
  auto map = ReadColmapText(site->map_colmap);
  if (!map) return std::cerr << map.error().message << "\n", 2;
  auto cad = LoadCadModel(site->cad_model);
  if (!cad) return std::cerr << cad.error().message << "\n", 2;
  auto clicks = ReadClicksJson(site->ground_truth);
  if (!clicks) return std::cerr << clicks.error().message << "\n", 2;
  g_site = new Loaded{*site, std::move(*map), std::move(*cad), nullptr, *clicks};
  g_site->scene = std::make_unique<RayCaster>(g_site->cad);
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
