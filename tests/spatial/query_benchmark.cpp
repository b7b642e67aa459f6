// Click-to-query latency at site scale (issue 4): a generated spatial database of ~1M CAD
// triangles, 5,000 keyframes and 1M map points; rays from keyframes through random pixels.
// Reports per-query latency percentiles (p50, p99) as counters, and the time to open the project
// from disk (LoadProject + CAD model + BVH + kd-tree).
//
//   build/tests/spatial/query_benchmark [--scratch DIR] [--reuse] [benchmark flags]
// --reuse opens the project an earlier run left in DIR instead of building it again (the build is
// deterministic; it takes ~14 s).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <random>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/spatial/query.hpp"
#include "plumbline/synth/building.hpp"
#include "plumbline/synth/flight.hpp"

namespace {

using namespace plumbline;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

fs::path g_project;
std::unique_ptr<SpatialDatabase> g_db;

// A 40-storey block with 80 x 80 bays: ~1M triangles as designed.
SiteConfig BigBuilding() {
  SiteConfig c;
  c.storeys = 40;
  c.bays = 80;
  c.bays_side = 80;
  c.seed = 4;
  return c;
}

void Build(const fs::path& scratch) {
  const SiteConfig config = BigBuilding();
  std::mt19937_64 rng(config.seed);
  SynthBuilding b = BuildProceduralBuilding(config, rng);
  std::cerr << "building: " << b.design.elements.size() << " elements, " << b.design.TriangleCount()
            << " triangles\n";
  fs::create_directories(scratch);
  // OBJ: assimp 5.2's glTF 2 exporter copies its growing buffer per mesh (minutes at 13k meshes).
  const fs::path cad_file = scratch / "big.obj";
  if (auto s = ExportCadModel(b.design, cad_file); !s) throw std::runtime_error(s.error().message);

  // 5,000 keyframes: passes along all four facades at 6-12 m, spacing chosen to reach the count.
  SiteConfig flight = config;
  flight.flight_facades = {"south", "east", "north", "west"};
  flight.pass_standoff_m = {6, 8, 10, 12, 9, 7, 11, 6, 10, 8};
  flight.pass_height_m = {5, 25, 45, 65, 85, 105, 125, 20, 60, 100};
  const double total_length = 4 * (80 * config.bay_width_m + 2 * flight.flight_margin_m) * 10;
  flight.keyframe_spacing_m = total_length / 5000.0;
  const std::vector<FlightPose> poses = PlanFlight(flight, b.facades);

  ProjectData p;
  p.cad_model = cad_file.string();
  p.images_dir = (scratch / "images").string();
  Camera cam;
  cam.width = 1920;
  cam.height = 1080;
  cam.fx = cam.fy = 1500;
  cam.cx = 959.5;
  cam.cy = 539.5;
  cam.k1 = -0.06;
  cam.k2 = 0.012;
  p.map.cameras.push_back(cam);
  for (size_t k = 0; k < poses.size(); ++k) {
    Keyframe kf;
    kf.id = static_cast<std::int64_t>(k);
    kf.image = "kf_" + std::to_string(k) + ".jpg";
    kf.cam_from_world = poses[k].cam_from_cad;  // map frame = CAD frame (identity registration)
    p.map.keyframes.push_back(kf);
  }
  // 1M map points on the surfaces (area-weighted), each referenced by the nearest keyframe.
  std::vector<std::pair<int, int>> tris;
  std::vector<double> cumulative;
  double area = 0;
  for (int e = 0; e < static_cast<int>(b.design.elements.size()); ++e) {
    const CadElement& el = b.design.elements[e];
    for (int t = 0; t < static_cast<int>(el.triangles.size()); ++t) {
      const auto& tri = el.triangles[t];
      area += 0.5 * (el.vertices[tri[1]] - el.vertices[tri[0]])
                        .cross(el.vertices[tri[2]] - el.vertices[tri[0]])
                        .norm();
      tris.emplace_back(e, t);
      cumulative.push_back(area);
    }
  }
  std::vector<Eigen::Vector3d> centres;
  for (const auto& kf : p.map.keyframes) centres.push_back(kf.cam_from_world.Center());
  const KdTree kf_tree(centres);
  std::uniform_real_distribution<double> u(0, 1);
  for (int i = 0; i < 1000000; ++i) {
    const size_t t =
        std::lower_bound(cumulative.begin(), cumulative.end(), u(rng) * area) - cumulative.begin();
    const CadElement& el = b.design.elements[tris[t].first];
    const auto& tri = el.triangles[tris[t].second];
    double a = u(rng), c = u(rng);
    if (a + c > 1) a = 1 - a, c = 1 - c;
    MapPoint mp;
    mp.id = i;
    mp.position = el.vertices[tri[0]] + a * (el.vertices[tri[1]] - el.vertices[tri[0]]) +
                  c * (el.vertices[tri[2]] - el.vertices[tri[0]]);
    mp.reference_keyframe = kf_tree.Nearest(mp.position)->index;
    mp.observations.push_back({mp.reference_keyframe, Eigen::Vector2d(960, 540)});
    p.map.points.push_back(std::move(mp));
  }
  p.registration.method = "identity";
  ApplyRegistration(p);
  g_project = scratch / "big.plumbline";
  if (auto s = SaveProject(p, g_project); !s) throw std::runtime_error(s.error().message);
  std::cerr << "project: " << p.map.keyframes.size() << " keyframes, " << p.map.points.size()
            << " points\n";
}

// Opening only: freeing the database again (a third of a second at 1M points) is left out.
void BM_OpenProject(benchmark::State& state) {
  for (auto _ : state) {
    auto db = SpatialDatabase::Open(g_project);
    if (!db) state.SkipWithError(db.error().message.c_str());
    benchmark::DoNotOptimize(db);
    state.PauseTiming();
    db = Error{"closed"};
    state.ResumeTiming();
  }
}
BENCHMARK(BM_OpenProject)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// The open's parts, one at a time, to say where its time goes.
void BM_OpenPartLoadProject(benchmark::State& state) {
  for (auto _ : state) {
    auto p = LoadProject(g_project);
    if (!p) state.SkipWithError(p.error().message.c_str());
    benchmark::DoNotOptimize(p);
    state.PauseTiming();
    p = Error{"closed"};
    state.ResumeTiming();
  }
}
BENCHMARK(BM_OpenPartLoadProject)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_OpenPartLoadCadModel(benchmark::State& state) {
  for (auto _ : state) {
    auto cad = LoadCadModel(g_db->project().cad_model);
    if (!cad) state.SkipWithError(cad.error().message.c_str());
    benchmark::DoNotOptimize(cad);
    state.PauseTiming();
    cad = Error{"closed"};
    state.ResumeTiming();
  }
}
BENCHMARK(BM_OpenPartLoadCadModel)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_OpenPartBuildBvh(benchmark::State& state) {
  for (auto _ : state) {
    RayCaster scene(g_db->cad());
    benchmark::DoNotOptimize(&scene);
  }
}
BENCHMARK(BM_OpenPartBuildBvh)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

void BM_OpenPartBuildKdTree(benchmark::State& state) {
  for (auto _ : state) {
    KdTree tree(g_db->project().point_in_cad);
    benchmark::DoNotOptimize(tree.size());
  }
}
BENCHMARK(BM_OpenPartBuildKdTree)->Unit(benchmark::kMillisecond)->UseRealTime()->Iterations(1);

// Rays from keyframe centres through random pixels; only rays that hit count.
void BM_QueryRay(benchmark::State& state) {
  std::mt19937_64 rng(11);
  const auto& kfs = g_db->project().map.keyframes;
  std::uniform_int_distribution<size_t> pick(0, kfs.size() - 1);
  std::uniform_real_distribution<double> px(0, 1);
  std::vector<double> ms;
  std::vector<std::pair<double, std::string>> slow;
  QueryOptions o;
  for (auto _ : state) {
    state.PauseTiming();
    const size_t k = pick(rng);
    const Camera& cam = g_db->CameraOf(k);
    const Rigid3d& pose = g_db->project().keyframe_cam_from_cad[k];
    const Eigen::Vector3d dir =
        pose.rotation.conjugate() * cam.RayFromPixel({px(rng) * cam.width, px(rng) * cam.height});
    state.ResumeTiming();
    const auto t0 = Clock::now();
    const QueryResult r = QueryRay(*g_db, pose.Center(), dir, o);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    slow.emplace_back(ms.back(), r.element_type);
    benchmark::DoNotOptimize(r.views.size());
  }
  // Which elements the slowest queries hit, for the docs' discussion of the tail.
  std::sort(slow.rbegin(), slow.rend());
  std::map<std::string, int> tail;
  for (size_t i = 0; i < std::min<size_t>(slow.size(), slow.size() / 100 + 1); ++i)
    ++tail[slow[i].second];
  for (const auto& [type, count] : tail)
    std::cerr << "slowest 1%: " << count << " x " << (type.empty() ? "miss" : type) << "\n";
  std::sort(ms.begin(), ms.end());
  state.counters["p50_ms"] = ms[ms.size() / 2];
  state.counters["p99_ms"] = ms[std::min(ms.size() - 1, ms.size() * 99 / 100)];
  state.counters["max_ms"] = ms.back();
}
BENCHMARK(BM_QueryRay)->Unit(benchmark::kMicrosecond)->Iterations(2000);

}  // namespace

int main(int argc, char** argv) {
  fs::path scratch = fs::temp_directory_path() / "plumbline-query-benchmark";
  bool reuse = false;
  std::vector<char*> rest = {argv[0]};
  for (int i = 1; i < argc; ++i) {
    if (!std::strcmp(argv[i], "--scratch") && i + 1 < argc)
      scratch = argv[++i];
    else if (!std::strcmp(argv[i], "--reuse"))
      reuse = true;
    else
      rest.push_back(argv[i]);
  }
  g_project = scratch / "big.plumbline";
  if (!reuse || !fs::exists(g_project)) {
    const auto t0 = Clock::now();
    Build(scratch);
    std::cerr << "built the database in "
              << std::chrono::duration<double>(Clock::now() - t0).count() << " s\n";
  }
  auto db = SpatialDatabase::Open(g_project);
  if (!db) return std::cerr << db.error().message << "\n", 2;
  g_db = std::move(*db);
  std::cerr << "CAD: " << g_db->cad().TriangleCount() << " triangles\n";
  int n = static_cast<int>(rest.size());
  benchmark::Initialize(&n, rest.data());
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
