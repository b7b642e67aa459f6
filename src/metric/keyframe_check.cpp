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
#include "view_consistency.hpp"

namespace plumbline {
namespace {

using Quad = std::array<Eigen::Vector2d, 4>;

bool Matches(const std::vector<DetectedWindow>& detections, const Quad& outline, const KeyframeCheckOptions& o) {
  return MatchOutline(detections, outline, o.match_centre_fraction, o.match_area_ratio) != nullptr;
}

std::string Percent(double fraction) {
  char buf[16];
  std::snprintf(buf, sizeof buf, "%.0f %%", 100 * fraction);
  return buf;
}

}  // namespace

Status KeyframeCheckOptions::Check() const {
  if (min_windows < 1) return Error{"keyframe check: min_windows must be at least 1"};
  if (!(min_window_agreement >= 0 && min_window_agreement <= 1) || !(min_point_fraction >= 0 && min_point_fraction <= 1))
    return Error{"keyframe check: the agreement fractions must be in [0, 1]"};
  if (!(point_distance_m > 0)) return Error{"keyframe check: point_distance_m must be positive"};
  if (!(match_centre_fraction > 0) || !(match_area_ratio >= 1))
    return Error{"keyframe check: match_centre_fraction > 0 and match_area_ratio >= 1 needed"};
  if (threads < 0) return Error{"keyframe check: threads must be >= 0 (0 = all cores)"};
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
  std::map<std::int64_t, std::size_t> index_of;
  for (std::size_t k = 0; k < n; ++k) index_of[keyframes[k].id] = k;

  // The windows each pose shows whole, as outlines in its image.
  std::vector<std::vector<Quad>> expected(n);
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

  // Points on the model, once per point, then counted per observing keyframe.
  std::vector<int> points(n, 0), on_model(n, 0);
  for (std::size_t i = 0; i < p.map.points.size(); ++i) {
    const bool on = db.scene().Closest(p.point_in_cad[i], o.point_distance_m).has_value();
    for (const Observation& ob : p.map.points[i].observations) {
      const auto it = index_of.find(ob.keyframe_id);
      if (it == index_of.end()) continue;
      ++points[it->second];
      on_model[it->second] += on;
    }
  }

  // Images, in parallel: decoding and the detector's threshold ladder are the cost. Half
  // resolution is kept for the views test.
  const bool views_test = !o.trusted_keyframes.empty();
  std::vector<int> agreeing(n, 0), detected(n, 0);
  std::vector<GrayImage> half(n);
  std::vector<std::size_t> work;
  for (std::size_t k = 0; k < n; ++k)
    if (views_test || static_cast<int>(expected[k].size()) >= o.min_windows) work.push_back(k);
  std::atomic<std::size_t> next{0};
  std::atomic<int> done{0};
  std::mutex mutex;
  std::string error;
  const int threads = std::max(1, std::min<int>(o.threads > 0 ? o.threads : std::thread::hardware_concurrency(),
                                                static_cast<int>(work.size())));
  auto worker = [&] {
    for (std::size_t w; (w = next++) < work.size();) {
      const std::size_t k = work[w];
      Result<GrayImage> image = LoadGrayImage(db.ImagePath(k));
      if (!image) {
        std::lock_guard<std::mutex> lock(mutex);
        if (error.empty()) error = image.error().message;
        continue;
      }
      if (static_cast<int>(expected[k].size()) >= o.min_windows) {
        const std::vector<DetectedWindow> found = DetectWindows(*image, o.detector);
        detected[k] = static_cast<int>(found.size());
        for (const Quad& outline : expected[k]) agreeing[k] += Matches(found, outline, o);
      }
      if (views_test) half[k] = view_consistency::HalfResolution(*image);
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
  if (!error.empty()) {
    r.error = error;
    return r;
  }

  // The views test: pairs that agree or disagree, and trust spread from the clicked keyframes.
  std::vector<std::vector<std::size_t>> agree_with(n), disagree_with(n);
  if (views_test) {
    const view_consistency::PairScores scores = view_consistency::ComparePairs(db, half, {});
    half.clear();
    for (const auto& [pair, nccs] : scores) {
      if (static_cast<int>(nccs.size()) < o.min_pair_samples) continue;
      std::vector<double> v = nccs;
      std::nth_element(v.begin(), v.begin() + v.size() / 2, v.end());
      const double median = v[v.size() / 2];
      ++r.pairs_compared;
      if (median >= o.agree_ncc) {
        ++r.pairs_agreeing;
        agree_with[pair.first].push_back(pair.second);
        agree_with[pair.second].push_back(pair.first);
      } else if (median < o.disagree_ncc) {
        ++r.pairs_disagreeing;
        disagree_with[pair.first].push_back(pair.second);
        disagree_with[pair.second].push_back(pair.first);
      }
    }
  }

  if (n >= 2) {
    std::vector<double> steps;
    for (std::size_t k = 1; k < n; ++k) steps.push_back((db.Geometry(k).centre - db.Geometry(k - 1).centre).norm());
    std::nth_element(steps.begin(), steps.begin() + steps.size() / 2, steps.end());
    r.median_step_m = steps[steps.size() / 2];
  }

  // The views test by runs of the flight (split where a step is more than run_step_factor times
  // the median): a run holding a trusted keyframe is trusted; another run is trusted when its
  // pairs with trusted runs agree and none disagrees, excluded when some disagree.
  std::vector<std::size_t> run_of(n, 0);
  std::vector<std::string> run_reason;
  std::vector<int> run_state;  // 1 trusted, -1 excluded, 0 open
  if (views_test) {
    const double run_limit = std::max(0.5, o.run_step_factor * r.median_step_m);
    for (std::size_t k = 1; k < n; ++k)
      run_of[k] = run_of[k - 1] + ((db.Geometry(k).centre - db.Geometry(k - 1).centre).norm() > run_limit ? 1 : 0);
    run_state.assign(run_of.back() + 1, 0);
    run_reason.assign(run_state.size(), "");
    for (std::int64_t id : o.trusted_keyframes)
      if (const auto it = index_of.find(id); it != index_of.end()) run_state[run_of[it->second]] = 1;
    for (bool changed = true; changed;) {
      changed = false;
      for (std::size_t run = 0; run < run_state.size(); ++run) {
        if (run_state[run] != 0) continue;
        int agree = 0, disagree = 0;
        std::string example;
        for (std::size_t k = 0; k < n; ++k) {
          if (run_of[k] != run) continue;
          for (std::size_t j : agree_with[k]) agree += run_state[run_of[j]] == 1;
          for (std::size_t j : disagree_with[k])
            if (run_state[run_of[j]] == 1) {
              ++disagree;
              if (example.empty()) example = keyframes[k].image + " against " + keyframes[j].image;
            }
        }
        // A right run can disagree now and then (a pair seen at a grazing angle, a patch on an
        // edge); a glued one disagrees wherever its walls end: on COLMAP's map of the sample preset
        // the glued runs had 11 and 26 % of their pairs with trusted runs disagreeing, the right
        // runs of the paper preset at most 0.8 %.
        if (disagree >= o.min_disagreeing_pairs && disagree >= o.min_disagreeing_share * (agree + disagree)) {
          run_state[run] = -1;
          std::size_t first = n, last = 0;
          for (std::size_t k = 0; k < n; ++k)
            if (run_of[k] == run) first = std::min(first, k), last = std::max(last, k);
          run_reason[run] = "its run of the flight (" + keyframes[first].image + " to " + keyframes[last].image +
                            ") shows the walls otherwise than trusted keyframes do through the model (" +
                            std::to_string(disagree) + " of " + std::to_string(agree + disagree) +
                            " pairs disagree, e.g. " + example + ")";
          changed = true;
        } else if (agree > 0) {
          run_state[run] = 1;
          changed = true;
        }
      }
    }
  }

  // A split reconstruction's other parts share no point with the registered one: their poses are
  // in frames of their own, which the clicks did not register.
  const std::vector<int> part = KeyframeParts(p.map);
  std::vector<bool> registered_part(PartCount(part), !views_test);
  for (std::int64_t id : o.trusted_keyframes)
    if (const auto it = index_of.find(id); it != index_of.end()) registered_part[part[it->second]] = true;
  for (std::int64_t id : o.placed_keyframes)
    if (const auto it = index_of.find(id); it != index_of.end()) registered_part[part[it->second]] = true;
  std::vector<int> part_size(registered_part.size(), 0);
  for (int q : part) ++part_size[q];

  r.run.assign(run_of.begin(), run_of.end());
  r.trusted_agreements.assign(n, 0);
  if (views_test)
    for (std::size_t k = 0; k < n; ++k)
      for (std::size_t j : agree_with[k])
        r.trusted_agreements[k] += run_of[j] != run_of[k] && run_state[run_of[j]] == 1;
  for (std::size_t k = 0; k < n; ++k) {
    KeyframeCheck c;
    c.keyframe_id = keyframes[k].id;
    c.windows_expected = static_cast<int>(expected[k].size());
    c.windows_agreeing = agreeing[k];
    c.points = points[k];
    c.points_on_model = on_model[k];
    const bool window_test = c.windows_expected >= o.min_windows && detected[k] > 0;
    const bool point_test = c.points >= o.min_points;
    const double window_share = c.windows_expected ? double(c.windows_agreeing) / c.windows_expected : 0;
    const double point_share = c.points ? double(c.points_on_model) / c.points : 0;
    if (!registered_part[part[k]]) {
      c.state = "excluded";
      c.reason = "in another part of the map (" + std::to_string(part_size[part[k]]) +
                 " keyframes sharing no map point with the registered ones: a split reconstruction), which the "
                 "clicks did not register; re-localised, or placed by clicks of its own (plumbline place)";
    } else if (views_test && run_state[run_of[k]] == -1) {
      c.state = "excluded";
      c.reason = run_reason[run_of[k]];
    } else if (window_test && window_share < o.min_window_agreement) {
      c.state = "excluded";
      c.reason = "its pose shows " + std::to_string(c.windows_expected) + " windows whole; its image has " +
                 std::to_string(c.windows_agreeing) + " of them where the model puts them";
    } else if (point_test && point_share < o.min_point_fraction) {
      c.state = "excluded";
      c.reason = "only " + Percent(point_share) + " of its " + std::to_string(c.points) + " map points lie on the model";
    } else if (window_test) {
      c.state = "agrees";
      c.reason = std::to_string(c.windows_agreeing) + " of " + std::to_string(c.windows_expected) +
                 " windows where the model puts them; " + Percent(point_share) + " of its points on the model";
    } else if (point_test) {
      c.state = "agrees";
      c.reason = Percent(point_share) + " of its " + std::to_string(c.points) +
                 " map points on the model (too few windows to check: " + std::to_string(c.windows_expected) + ")";
    } else {
      c.state = "undecided";
      c.reason = c.windows_expected >= o.min_windows ? "no window detected in its image, and too few map points"
                                                     : "too few windows and map points to tell";
    }
    (c.state == "agrees" ? r.agrees : c.state == "excluded" ? r.excluded : r.undecided)++;
    r.keyframes.push_back(std::move(c));
  }
  return r;
}

}  // namespace plumbline
