#include "plumbline/metric/keyframe_check.hpp"

#include <algorithm>
#include <array>
#include <atomic>
#include <cmath>
#include <cstdio>
#include <map>
#include <mutex>
#include <thread>

#include "plumbline/slam/map_parts.hpp"
#include "plumbline/spatial/query.hpp"
#include "plumbline/util/parallel.hpp"
#include "view_consistency.hpp"

namespace plumbline {
namespace {

using Quad = std::array<Eigen::Vector2d, 4>;

bool Matches(const std::vector<DetectedWindow>& detections, const Quad& outline,
             const KeyframeCheckOptions& o) {
  return MatchOutline(detections, outline, o.match_centre_fraction, o.match_area_ratio) != nullptr;
}

std::string Percent(double fraction) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f %%", 100 * fraction);
  return buf;
}

using KeyframeIndex = std::map<std::int64_t, std::size_t>;  // keyframe id -> map order

// The windows each pose shows whole, as outlines in its image.
std::vector<std::vector<Quad>> ExpectedWindows(const SpatialDatabase& db,
                                               const KeyframeIndex& index_of) {
  const ProjectData& p = db.project();
  std::vector<std::vector<Quad>> expected(p.map.keyframes.size());
  QueryOptions all;
  all.top_k = -1;
  all.max_evaluations = 0;
  for (std::size_t e = 0; e < db.cad().elements.size(); ++e) {
    if (db.cad().elements[e].type != "IfcWindow") continue;
    const ElementFace face = OutwardFace(db, static_cast<int>(e));
    for (const RankedView& v : RankViews(db, face, all)) {
      if (!v.whole) continue;
      const std::size_t k = index_of.at(v.keyframe);
      Quad outline;
      bool projects = true;
      for (int i = 0; i < 4; ++i) {
        const auto px = db.CameraOf(k).Project(p.keyframe_cam_from_cad[k] * face.corners[i]);
        projects = projects && px.has_value();
        if (px) outline[i] = *px;
      }
      if (projects) expected[k].push_back(outline);
    }
  }
  return expected;
}

// Per keyframe, the map points it observes and how many of them lie on the model.
struct PointCounts {
  std::vector<int> points, on_model;
};

// Points on the model, once per point, then counted per observing keyframe.
PointCounts CountPointsOnModel(const SpatialDatabase& db, const KeyframeIndex& index_of,
                               double distance_m) {
  const ProjectData& p = db.project();
  const std::size_t n = p.map.keyframes.size();
  PointCounts c{std::vector<int>(n, 0), std::vector<int>(n, 0)};
  for (std::size_t i = 0; i < p.map.points.size(); ++i) {
    const bool on = db.scene().Closest(p.point_in_cad[i], distance_m).has_value();
    for (const Observation& ob : p.map.points[i].observations) {
      const auto it = index_of.find(ob.keyframe_id);
      if (it == index_of.end()) continue;
      ++c.points[it->second];
      c.on_model[it->second] += on;
    }
  }
  return c;
}

// What the images say, per keyframe: the windows detected, the expected windows among them, and
// the image at half resolution for the views test.
struct ImageEvidence {
  std::vector<int> agreeing, detected;
  std::vector<view_consistency::HalfImage> half;
  std::vector<std::string> errors;  // per keyframe, why its image could not be read (or empty)
  int read = 0, failed = 0;         // images read, images that could not be
};

// One keyframe's image read, its windows detected and its half-resolution copy made into out;
// the error (naming the file) when it cannot be read or its detection throws.
Status ReadOneImage(const SpatialDatabase& db, std::size_t k, const std::vector<Quad>& expected,
                    bool views_test, const KeyframeCheckOptions& o, ImageEvidence& out) {
  try {
    Result<GrayImage> image = LoadGrayImage(db.ImagePath(k));
    if (!image) return image.error();
    if (static_cast<int>(expected.size()) >= o.min_windows) {
      const std::vector<DetectedWindow> found = DetectWindows(*image, o.detector);
      out.detected[k] = static_cast<int>(found.size());
      for (const Quad& outline : expected) out.agreeing[k] += Matches(found, outline, o);
    }
    if (views_test) out.half[k] = view_consistency::HalfResolution(*image);
  } catch (const std::exception& e) {
    out.detected[k] = out.agreeing[k] = 0;
    return Error{db.ImagePath(k).string() + ": its window detection threw: " + e.what()};
  }
  return Ok{};
}

// Images, in parallel: decoding and the detector's threshold ladder are the cost. Only keyframes
// with enough expected windows are read, all of them for the views test.
ImageEvidence ReadImages(const SpatialDatabase& db, const std::vector<std::vector<Quad>>& expected,
                         bool views_test, const KeyframeCheckOptions& o) {
  const std::size_t n = expected.size();
  ImageEvidence out{std::vector<int>(n, 0), std::vector<int>(n, 0),
                    std::vector<view_consistency::HalfImage>(n), std::vector<std::string>(n)};
  std::vector<std::size_t> work;
  for (std::size_t k = 0; k < n; ++k)
    if (views_test || static_cast<int>(expected[k].size()) >= o.min_windows) work.push_back(k);
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex mutex;
  const int threads =
      std::max(1, std::min<int>(ThreadCount(o.threads), static_cast<int>(work.size())));
  auto worker = [&] {
    for (std::size_t w; (w = next++) < work.size();) {
      const std::size_t k = work[w];
      // Each keyframe writes its own entries of out; the counts are under the lock.
      const Status read = ReadOneImage(db, k, expected[k], views_test, o, out);
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (!read) out.errors[k] = read.error().message;
        ++(read ? out.read : out.failed);
      }
      const int d = ++done;
      if (o.progress) {
        std::lock_guard<std::mutex> lock(mutex);
        o.progress(d, static_cast<int>(work.size()));
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return out;
}

// Per keyframe, the keyframes whose images agree (disagree) with it where both see a wall.
struct PairVerdicts {
  std::vector<std::vector<std::size_t>> agree_with, disagree_with;
};

// The views test's pairs (median NCC of their comparisons), counted into the report; `half` is
// released once compared. Empty lists without the views test.
PairVerdicts JudgePairs(const SpatialDatabase& db, std::vector<view_consistency::HalfImage>& half,
                        std::size_t n, bool views_test, const KeyframeCheckOptions& o,
                        KeyframeCheckReport& r) {
  PairVerdicts v{std::vector<std::vector<std::size_t>>(n),
                 std::vector<std::vector<std::size_t>>(n)};
  if (!views_test) return v;
  view_consistency::Options compare;
  compare.threads = o.threads;
  const view_consistency::PairScores scores = view_consistency::ComparePairs(db, half, compare);
  half.clear();
  for (const auto& [pair, nccs] : scores) {
    if (static_cast<int>(nccs.size()) < o.min_pair_samples) continue;
    std::vector<double> sorted = nccs;
    std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
    const double median = sorted[sorted.size() / 2];
    ++r.pairs_compared;
    if (median >= o.agree_ncc) {
      ++r.pairs_agreeing;
      v.agree_with[pair.first].push_back(pair.second);
      v.agree_with[pair.second].push_back(pair.first);
    } else if (median < o.disagree_ncc) {
      ++r.pairs_disagreeing;
      v.disagree_with[pair.first].push_back(pair.second);
      v.disagree_with[pair.second].push_back(pair.first);
    }
  }
  return v;
}

// The median distance between consecutive keyframes' centres (n >= 2).
double MedianStep(const SpatialDatabase& db, std::size_t n) {
  std::vector<double> steps;
  for (std::size_t k = 1; k < n; ++k)
    steps.push_back((db.Geometry(k).centre - db.Geometry(k - 1).centre).norm());
  std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
  return steps[steps.size() / 2];
}

// The runs of the flight and the views test's verdict on each.
struct Runs {
  std::vector<std::size_t> run_of;  // per keyframe (all 0 without the views test)
  std::vector<int> state;           // per run: 1 trusted, -1 excluded, 0 open
  std::vector<std::string> reason;  // per run, why it is excluded
};

// A run's pairs with trusted runs: how many agree and disagree, and a disagreeing one by name.
struct RunTally {
  int agree = 0, disagree = 0;
  std::string example;
};
RunTally TallyRun(std::size_t run, const Runs& runs, const PairVerdicts& pairs,
                  const std::vector<Keyframe>& keyframes) {
  RunTally t;
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    if (runs.run_of[k] != run) continue;
    for (std::size_t j : pairs.agree_with[k]) t.agree += runs.state[runs.run_of[j]] == 1;
    for (std::size_t j : pairs.disagree_with[k])
      if (runs.state[runs.run_of[j]] == 1) {
        ++t.disagree;
        if (t.example.empty()) t.example = keyframes[k].image + " against " + keyframes[j].image;
      }
  }
  return t;
}

// Why an excluded run is: its extent, and its share of disagreeing pairs.
std::string RunReason(std::size_t run, const Runs& runs, const RunTally& t,
                      const std::vector<Keyframe>& keyframes) {
  const std::size_t n = keyframes.size();
  std::size_t first = n, last = 0;
  for (std::size_t k = 0; k < n; ++k)
    if (runs.run_of[k] == run) first = std::min(first, k), last = std::max(last, k);
  return "its run of the flight (" + keyframes[first].image + " to " + keyframes[last].image +
         ") shows the walls otherwise than trusted keyframes do through the model (" +
         std::to_string(t.disagree) + " of " + std::to_string(t.agree + t.disagree) +
         " pairs disagree, e.g. " + t.example + ")";
}

// The views test by runs of the flight (split where a step is more than run_step_factor times the
// median): a run holding a trusted keyframe is trusted; another run is trusted when its pairs with
// trusted runs agree and none disagrees, excluded when some disagree.
Runs JudgeRuns(const SpatialDatabase& db, const KeyframeIndex& index_of, const PairVerdicts& pairs,
               double median_step_m, const KeyframeCheckOptions& o) {
  const std::vector<Keyframe>& keyframes = db.project().map.keyframes;
  const std::size_t n = keyframes.size();
  Runs runs;
  runs.run_of.assign(n, 0);
  const double run_limit = std::max(0.5, o.run_step_factor * median_step_m);
  for (std::size_t k = 1; k < n; ++k)
    runs.run_of[k] =
        runs.run_of[k - 1] +
        ((db.Geometry(k).centre - db.Geometry(k - 1).centre).norm() > run_limit ? 1 : 0);
  runs.state.assign(runs.run_of.back() + 1, 0);
  runs.reason.assign(runs.state.size(), "");
  for (std::int64_t id : o.trusted_keyframes)
    if (const auto it = index_of.find(id); it != index_of.end())
      runs.state[runs.run_of[it->second]] = 1;
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t run = 0; run < runs.state.size(); ++run) {
      if (runs.state[run] != 0) continue;
      const RunTally t = TallyRun(run, runs, pairs, keyframes);
      // A right run can disagree now and then (a pair seen at a grazing angle, a patch on an
      // edge); a glued one disagrees wherever its walls end: on COLMAP's map of the sample preset
      // the glued runs had 11 and 26 % of their pairs with trusted runs disagreeing, the right
      // runs of the paper preset at most 0.8 %.
      if (t.disagree >= o.min_disagreeing_pairs &&
          t.disagree >= o.min_disagreeing_share * (t.agree + t.disagree)) {
        runs.state[run] = -1;
        runs.reason[run] = RunReason(run, runs, t, keyframes);
        changed = true;
      } else if (t.agree > 0) {
        runs.state[run] = 1;
        changed = true;
      }
    }
  }
  return runs;
}

// The map's parts, and which of them were registered (or placed) and may be checked.
struct Parts {
  std::vector<int> part;         // per keyframe
  std::vector<bool> registered;  // per part
  std::vector<int> size;         // per part, its keyframes
};

// A split reconstruction's other parts share no point with the registered one: their poses are in
// frames of their own, which the clicks did not register. Without the views test every part is.
Parts RegisteredParts(const ProjectData& p, const KeyframeIndex& index_of, bool views_test,
                      const KeyframeCheckOptions& o) {
  Parts parts;
  parts.part = KeyframeParts(p.map);
  parts.registered.assign(PartCount(parts.part), !views_test);
  for (std::int64_t id : o.trusted_keyframes)
    if (const auto it = index_of.find(id); it != index_of.end())
      parts.registered[parts.part[it->second]] = true;
  for (std::int64_t id : o.placed_keyframes)
    if (const auto it = index_of.find(id); it != index_of.end())
      parts.registered[parts.part[it->second]] = true;
  parts.size.assign(parts.registered.size(), 0);
  for (int q : parts.part) ++parts.size[q];
  return parts;
}

// The verdict on a keyframe of a registered part in no excluded run, from its windows (`detected`
// in its image) and its points.
void JudgeEvidence(int detected, const KeyframeCheckOptions& o, KeyframeCheck& c) {
  const bool window_test = c.windows_expected >= o.min_windows && detected > 0;
  const bool point_test = c.points >= o.min_points;
  const double window_share =
      c.windows_expected ? double(c.windows_agreeing) / c.windows_expected : 0;
  const double point_share = c.points ? double(c.points_on_model) / c.points : 0;
  if (window_test && window_share < o.min_window_agreement) {
    c.state = "excluded";
    c.reason = "its pose shows " + std::to_string(c.windows_expected) +
               " windows whole; its image has " + std::to_string(c.windows_agreeing) +
               " of them where the model puts them";
  } else if (point_test && point_share < o.min_point_fraction) {
    c.state = "excluded";
    c.reason = "only " + Percent(point_share) + " of its " + std::to_string(c.points) +
               " map points lie on the model";
  } else if (window_test) {
    c.state = "agrees";
    c.reason = std::to_string(c.windows_agreeing) + " of " + std::to_string(c.windows_expected) +
               " windows where the model puts them; " + Percent(point_share) +
               " of its points on the model";
  } else if (point_test) {
    c.state = "agrees";
    c.reason = Percent(point_share) + " of its " + std::to_string(c.points) +
               " map points on the model (too few windows to check: " +
               std::to_string(c.windows_expected) + ")";
  } else {
    c.state = "undecided";
    c.reason = c.windows_expected >= o.min_windows
                   ? "no window detected in its image, and too few map points"
                   : "too few windows and map points to tell";
  }
}

}  // namespace

Status KeyframeCheckOptions::Check() const {
  if (min_windows < 1) return Error{"keyframe check: min_windows must be at least 1"};
  if (!(min_window_agreement >= 0 && min_window_agreement <= 1) ||
      !(min_point_fraction >= 0 && min_point_fraction <= 1))
    return Error{"keyframe check: the agreement fractions must be in [0, 1]"};
  if (!(point_distance_m > 0)) return Error{"keyframe check: point_distance_m must be positive"};
  if (!(match_centre_fraction > 0) || !(match_area_ratio >= 1))
    return Error{"keyframe check: match_centre_fraction > 0 and match_area_ratio >= 1 needed"};
  if (threads < 0) return Error{"keyframe check: threads must be >= 0 (0 = all cores)"};
  if (Status s = detector.Check(); !s)
    return Error{"keyframe check: detector." + s.error().message};
  return Ok{};
}

KeyframeCheckReport CheckKeyframes(const SpatialDatabase& db, const KeyframeCheckOptions& o) {
  KeyframeCheckReport r;
  if (Status s = o.Check(); !s) {
    r.error = s.error().message;
    return r;
  }
  const ProjectData& p = db.project();
  const auto& keyframes = p.map.keyframes;
  const std::size_t n = keyframes.size();
  KeyframeIndex index_of;
  for (std::size_t k = 0; k < n; ++k) index_of[keyframes[k].id] = k;

  const std::vector<std::vector<Quad>> expected = ExpectedWindows(db, index_of);
  const PointCounts points = CountPointsOnModel(db, index_of, o.point_distance_m);
  const bool views_test = !o.trusted_keyframes.empty();
  ImageEvidence images = ReadImages(db, expected, views_test, o);
  if (images.failed > 0 && images.read == 0) {  // nothing to check against: the folder is wrong
    r.error = *std::find_if(images.errors.begin(), images.errors.end(),
                            [](const std::string& e) { return !e.empty(); });
    return r;
  }
  r.unreadable_images = images.failed;
  const PairVerdicts pairs = JudgePairs(db, images.half, n, views_test, o, r);
  if (n >= 2) r.median_step_m = MedianStep(db, n);
  const Runs runs = views_test ? JudgeRuns(db, index_of, pairs, r.median_step_m, o)
                               : Runs{std::vector<std::size_t>(n, 0), {}, {}};
  const Parts parts = RegisteredParts(p, index_of, views_test, o);

  r.run.assign(runs.run_of.begin(), runs.run_of.end());
  r.trusted_agreements.assign(n, 0);
  if (views_test)
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t j : pairs.agree_with[k])
        r.trusted_agreements[k] +=
            runs.run_of[j] != runs.run_of[k] && runs.state[runs.run_of[j]] == 1;
  for (std::size_t k = 0; k < n; ++k) {
    KeyframeCheck c;
    c.keyframe_id = keyframes[k].id;
    c.windows_expected = static_cast<int>(expected[k].size());
    c.windows_agreeing = images.agreeing[k];
    c.points = points.points[k];
    c.points_on_model = points.on_model[k];
    if (!parts.registered[parts.part[k]]) {
      c.state = "excluded";
      c.reason =
          "in another part of the map (" + std::to_string(parts.size[parts.part[k]]) +
          " keyframes sharing no map point with the registered ones: a split reconstruction), "
          "which the "
          "clicks did not register; re-localised, or placed by clicks of its own (plumbline place)";
    } else if (views_test && runs.state[runs.run_of[k]] == -1) {
      c.state = "excluded";
      c.reason = runs.reason[runs.run_of[k]];
    } else {
      JudgeEvidence(images.detected[k], o, c);
      // Its points alone decided (the window and views tests need the image): say why.
      if (!images.errors[k].empty())
        c.reason = "its image could not be read (" + images.errors[k] + "); " + c.reason;
    }
    (c.state == "agrees" ? r.agrees : c.state == "excluded" ? r.excluded : r.undecided)++;
    r.keyframes.push_back(std::move(c));
  }
  return r;
}

}  // namespace plumbline
