// plumbline synth: generate a synthetic inspection site.
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "plumbline/synth/site.hpp"

namespace plumbline::cli {

int Fail(const char* command, const std::string& message) {
  std::cerr << "plumbline " << command << ": error: " << message << "\n";
  return 2;
}

int RunSynth(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(argc, argv, 2,
                         {"--out", "--preset", "--config", "--set", "--model", "--threads"},
                         {"--force", "--help", "--quiet"}, &args);
      !e.empty())
    return Fail("synth", e);
  if (args.Has("--help")) {
    std::cout
        << "usage: plumbline synth --out DIR [--preset tiny|sample|paper|large | --config FILE]\n"
           "                       [--set key=value ...] [--model CAD_FILE] [--force]\n"
           "                       [--threads N] [--quiet]\n"
           "Config keys: docs/synthetic-site.md. Presets: "
        << PresetDir().string() << "\n";
    return 0;
  }
  const auto out = args.Get("--out");
  if (!out) return Fail("synth", "--out DIR is required");
  if (args.Get("--preset") && args.Get("--config"))
    return Fail("synth", "give --preset or --config, not both");
  const std::string source = args.Get("--config").value_or(args.Get("--preset").value_or("sample"));
  std::vector<std::string> overrides = args.GetAll("--set");
  if (auto model = args.Get("--model"))
    overrides.push_back("model=" + nlohmann::json(*model).dump());
  auto config = LoadSiteConfig(source, overrides);
  if (!config) return Fail("synth", config.error().message);

  SynthOptions options;
  options.overwrite = args.Has("--force");
  if (auto t = args.Get("--threads")) {
    long n = 0;
    if (!ParseInt(*t, &n) || n < 0 || n > 256)
      return Fail("synth", "--threads must be 0 (all) .. 256");
    options.threads = static_cast<int>(n);
  }
  const bool quiet = args.Has("--quiet");
  options.progress = [quiet](const std::string& stage, int done, int total) {
    if (quiet) return;
    std::fprintf(stderr, "\r[synth] %-10s %4d/%-4d", stage.c_str(), done, total);
    if (done == total) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
  auto report = GenerateSite(*config, *out, options);
  if (!report) return Fail("synth", report.error().message);
  nlohmann::json j = {{"site", *out},
                      {"name", config->name},
                      {"keyframes", report->keyframes},
                      {"map_points", report->map_points},
                      {"observations", report->observations},
                      {"windows", report->windows},
                      {"cad_triangles", report->cad_triangles},
                      {"seconds", report->seconds}};
  if (!config->stages.empty()) j["flights"] = report->flights;
  std::cout << j.dump(2) << "\n";
  return 0;
}

}  // namespace plumbline::cli
