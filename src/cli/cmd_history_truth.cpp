// plumbline history --truth: the states, sizes and changes against a generated sequence's truth
// (sequence.json and each flight's site, docs/synthetic-site.md "Sequences").
#include <cmath>
#include <map>
#include <set>

#include <nlohmann/json.hpp>

#include "plumbline/eval/site_truth.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/util/files.hpp"

namespace plumbline::cli {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// One flight's truth: per element, its state, as-built size and whether a true pose shows it whole.
struct TruthWindow {
  std::string state;
  double width_m = 0, height_m = 0;
  bool seen_whole = false;
};
using FlightTruth = std::map<std::string, TruthWindow>;

// Seen whole from outside: by a true pose that shows it whole and stands on its outward side (a
// window without glass also shows the far side's windows, from within, which nobody inspects).
Result<FlightTruth> LoadFlightTruth(const fs::path& site_dir) {
  auto site = LoadSite(site_dir);
  if (!site) return site.error();
  auto seen = WindowsSeenWholeBy(*site);
  if (!seen) return seen.error();
  FlightTruth truth;
  for (std::size_t i = 0; i < site->windows.size(); ++i) {
    const SiteWindowTruth& w = site->windows[i];
    const auto& c = w.asbuilt_corners;  // TL TR BR BL from outside
    const Eigen::Vector3d normal = (c[1] - c[0]).cross(c[0] - c[3]).normalized();
    const Eigen::Vector3d centre = (c[0] + c[1] + c[2] + c[3]) / 4;
    bool outside = false;
    for (std::size_t k = 0; k < site->keyframes.size(); ++k)
      outside = outside || ((*seen)[i][k] &&
                            normal.dot(site->keyframes[k].cam_from_cad.Center() - centre) > 0);
    truth[w.element] = {w.state, w.asbuilt_width_m, w.asbuilt_height_m, outside};
  }
  return truth;
}

// The truth of each flight of `history`, by its date in sequence.json.
Result<std::vector<FlightTruth>> LoadTruths(const json& history, const fs::path& sequence_dir) {
  auto text = ReadFileBytes(sequence_dir / "sequence.json");
  if (!text) return text.error();
  const json sequence = json::parse(*text, nullptr, false);
  if (!sequence.is_object() || !sequence.contains("flights") || !sequence["flights"].is_array())
    return Error{(sequence_dir / "sequence.json").string() + ": not a plumbline sequence"};
  std::vector<FlightTruth> truths;
  for (const json& f : history["flights"]) {
    const std::string date = f["date"];
    const json* match = nullptr;
    for (const json& s : sequence["flights"])
      if (s.is_object() && s.contains("date") && s["date"] == date && s.contains("folder") &&
          s["folder"].is_string())
        match = &s;
    if (!match) return Error{sequence_dir.string() + ": no flight on " + date + " in its truth"};
    auto truth = LoadFlightTruth(sequence_dir / match->at("folder").get<std::string>());
    if (!truth) return truth.error();
    truths.push_back(std::move(*truth));
  }
  return truths;
}

}  // namespace

json HistoryAgainstTruth(const json& history, const fs::path& sequence_dir, double tolerance_m) {
  auto truths = LoadTruths(history, sequence_dir);
  if (!truths) return {{"error", truths.error().message}};
  int pairs = 0, right = 0, measured = 0;
  double max_w = 0, max_h = 0, sum_w = 0, sum_h = 0;
  std::map<std::string, int> confusion;  // "truth->found"
  std::set<std::pair<std::string, std::string>> true_changes, found_changes;
  json wrong = json::array();
  for (const json& w : history["windows"]) {
    const std::string element = w["element"];
    const TruthWindow* previous = nullptr;
    for (std::size_t f = 0; f < w["states"].size(); ++f) {
      const json& s = w["states"][f];
      const auto it = (*truths)[f].find(element);
      if (it == (*truths)[f].end()) return {{"error", element + ": not in the truth"}};
      const TruthWindow& t = it->second;
      const std::string date = s["date"];
      // A true change: the state, or the as-built width or height beyond the tolerance, since the
      // last flight that showed the window whole (as history compares with the last that saw it).
      if (previous && t.seen_whole &&
          (previous->state != t.state || std::abs(previous->width_m - t.width_m) > tolerance_m ||
           std::abs(previous->height_m - t.height_m) > tolerance_m))
        true_changes.insert({element, date});
      if (t.seen_whole) previous = &t;
      if (!t.seen_whole) continue;
      ++pairs;
      const std::string found = s["state"];
      ++confusion[t.state + "->" + found];
      if (found == t.state)
        ++right;
      else
        wrong.push_back(
            {{"element", element}, {"date", date}, {"truth", t.state}, {"found", found}});
      if (s.contains("width_m") && t.state != "opening") {
        const double ew = std::abs(s["width_m"].get<double>() - t.width_m);
        const double eh = std::abs(s["height_m"].get<double>() - t.height_m);
        ++measured;
        max_w = std::max(max_w, ew), max_h = std::max(max_h, eh);
        sum_w += ew * ew, sum_h += eh * eh;
      }
    }
    for (const json& c : w["changes"]) found_changes.insert({element, c["date"]});
  }
  int changes_found = 0;
  json missed = json::array(), extra = json::array();
  for (const auto& c : true_changes) {
    if (found_changes.count(c))
      ++changes_found;
    else
      missed.push_back({{"element", c.first}, {"date", c.second}});
  }
  for (const auto& c : found_changes)
    if (!true_changes.count(c)) extra.push_back({{"element", c.first}, {"date", c.second}});
  return {{"pairs_seen_whole", pairs},
          {"states_right", right},
          {"state_accuracy", pairs ? static_cast<double>(right) / pairs : 0.0},
          {"confusion", confusion},
          {"wrong", wrong},
          {"sizes_measured", measured},
          {"max_abs_width_error_m", max_w},
          {"max_abs_height_error_m", max_h},
          {"rms_width_error_m", measured ? std::sqrt(sum_w / measured) : 0.0},
          {"rms_height_error_m", measured ? std::sqrt(sum_h / measured) : 0.0},
          {"true_changes", true_changes.size()},
          {"changes_found_at_their_flight", changes_found},
          {"changes_missed", missed},
          {"changes_not_true", extra}};
}

}  // namespace plumbline::cli
