// plumbline history: each window's state and size through the project's flights (issue 17), the
// changes between flights with the first flight that shows each and its best photo; against a
// generated sequence's truth with --truth.
#include <cmath>
#include <iostream>
#include <map>

#include <nlohmann/json.hpp>

#include "args.hpp"
#include "commands.hpp"
#include "plumbline/eval/site_truth.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/metric/window_history.hpp"
#include "plumbline/util/files.hpp"

namespace plumbline::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A change as the JSON of `history --json`.
json ChangeJson(const WindowChange& c) {
  json j = {{"flight", c.flight_id},  {"date", c.date},  {"from", c.from}, {"to", c.to},
            {"keyframe", c.keyframe}, {"image", c.image}};
  if (c.sized) j["width_change_m"] = c.width_change_m, j["height_change_m"] = c.height_change_m;
  return j;
}

json HistoryJson(const std::vector<FlightWindowStates>& columns, const std::string& element,
                 double tolerance_m) {
  json flights = json::array(), windows = json::array();
  for (const FlightWindowStates& c : columns)
    flights.push_back({{"id", c.flight.flight_id}, {"date", c.flight.date}});
  const std::vector<WindowState>& first = columns.front().states;
  for (std::size_t w = 0; w < first.size(); ++w) {
    if (!element.empty() && first[w].element.find(element) == std::string::npos) continue;
    json states = json::array();
    for (const FlightWindowStates& c : columns) {
      const WindowState& s = c.states[w];
      json j = {{"flight", c.flight.flight_id},
                {"date", c.flight.date},
                {"state", s.state},
                {"confidence", s.confidence},
                {"views_whole", s.views_whole},
                {"keyframe", s.keyframe},
                {"image", s.image}};
      if (s.measured) j["width_m"] = s.width_m, j["height_m"] = s.height_m;
      if (s.texture_ratio > 0) j["texture_ratio"] = s.texture_ratio;
      if (s.bar_share > 0) j["bar_share"] = s.bar_share;
      states.push_back(j);
    }
    json changes = json::array();
    for (const WindowChange& c : WindowChanges(columns, w, tolerance_m))
      changes.push_back(ChangeJson(c));
    windows.push_back({{"element", first[w].element},
                       {"guid", first[w].guid},
                       {"states", states},
                       {"changes", changes}});
  }
  return {{"flights", flights}, {"tolerance_m", tolerance_m}, {"windows", windows}};
}

// The table for a person: one row per window, one column per flight.
void PrintTable(const json& history) {
  std::printf("%-44s", "window");
  for (const json& f : history["flights"])
    std::printf(" %-16s", f["date"].get<std::string>().c_str());
  std::printf("\n");
  for (const json& w : history["windows"]) {
    std::printf("%-44s", w["element"].get<std::string>().substr(0, 44).c_str());
    for (const json& s : w["states"]) {
      std::string cell = s["state"];
      if (s.contains("width_m")) {
        char size[32];
        std::snprintf(size, sizeof size, " %.2fx%.2f", s["width_m"].get<double>(),
                      s["height_m"].get<double>());
        cell += size;
      }
      std::printf(" %-16s", cell.c_str());
    }
    std::printf("\n");
    for (const json& c : w["changes"])
      std::printf("    %s: %s -> %s (best photo %s)\n", c["date"].get<std::string>().c_str(),
                  c["from"].get<std::string>().c_str(), c["to"].get<std::string>().c_str(),
                  c["image"].get<std::string>().c_str());
  }
}

}  // namespace

json HistoryAgainstTruth(const json& history, const fs::path& sequence_dir, double tolerance_m);

int RunHistory(int argc, char** argv) {
  Args args;
  if (auto e = ParseArgs(argc, argv, 2, {"--element", "--truth", "--tolerance"},
                         {"--help", "--json", "--quiet"}, &args);
      !e.empty())
    return Fail("history", e);
  if (args.Has("--help") || args.positional.size() != 1) {
    std::cout << "usage: plumbline history PROJECT [--element NAME] [--json] [--tolerance M]\n"
                 "                         [--truth SEQUENCE_DIR]\n"
                 "  each window's state (not seen, opening, frame, glazed) and measured size in\n"
                 "  every registered flight, and the changes between flights with the first\n"
                 "  flight that shows each and its best photo. --tolerance: a size change beyond\n"
                 "  it is a change (default 0.05 m). --truth: against a generated sequence.\n";
    return args.Has("--help") ? 0 : 1;
  }
  const fs::path file = args.positional[0];
  double tolerance_m = 0.05;
  if (auto t = args.Get("--tolerance"))
    if (!ParseDouble(*t, &tolerance_m) || !(tolerance_m > 0) || tolerance_m > 1)
      return Fail("history", "--tolerance must be a distance in metres, > 0 and <= 1");
  auto project = LoadProject(file);
  if (!project) return Fail("history", project.error().message);
  FlightProgress progress;
  if (!args.Has("--quiet"))
    progress = [](const FlightSummary& f, int, int) {
      std::fprintf(stderr, "plumbline: flight %lld (%s)\n", static_cast<long long>(f.flight_id),
                   f.date.empty() ? "undated" : f.date.c_str());
    };
  auto columns = StatesOfEveryFlight(file, *project, progress);
  if (!columns) return Fail("history", columns.error().message);
  json history = HistoryJson(*columns, args.Get("--element").value_or(""), tolerance_m);
  if (auto truth = args.Get("--truth")) {
    json against = HistoryAgainstTruth(history, *truth, tolerance_m);
    if (against.contains("error")) return Fail("history", against["error"]);
    history["truth"] = against;
  }
  if (args.Has("--json")) {
    std::cout << history.dump(2) << "\n";
  } else {
    PrintTable(history);
  }
  return 0;
}

}  // namespace plumbline::cli
