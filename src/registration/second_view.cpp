#include "plumbline/registration/second_view.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "plumbline/registration/click_checks.hpp"
#include "plumbline/registration/horn.hpp"

namespace plumbline {
namespace {

std::string Fixed(double v, int digits) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

// The NCC matcher speaks of "keyframe 1"; here the keyframe has a real id.
std::string NameKeyframe(std::string message, std::int64_t id) {
  const std::string generic = "keyframe 1";
  const std::size_t at = message.find(generic);
  if (at != std::string::npos)
    message.replace(at, generic.size(), "keyframe " + std::to_string(id));
  return message;
}

double MaxPairwiseDistance(const std::array<Eigen::Vector3d, 4>& p) {
  double d = 0;
  for (int i = 0; i < 4; ++i)
    for (int j = i + 1; j < 4; ++j) d = std::max(d, (p[i] - p[j]).norm());
  return d;
}

// One consistent combination of peaks in one candidate.
struct Solution {
  std::size_t candidate = 0;
  std::array<int, 4> peak{};
  std::array<Eigen::Vector3d, 4> points;  // map frame
  double residual_rel = 0, depth_error = 0;
  int support = 0;
};

// What one candidate keyframe saw of the four clicks: the matches, and per corner a
// triangulation for each of its peaks.
struct CandidateMatches {
  std::array<NccMatch, 4> matches;
  std::array<std::vector<Triangulated>, 4> points;
};

// The clicked keyframe and its camera, which every candidate is matched against.
struct ClickedView {
  const Keyframe* keyframe = nullptr;
  const Camera* camera = nullptr;
};

// Loads the candidate's image and matches the four clicks into it, triangulating every peak.
// False, with the candidate's message set, when the image is unusable or a corner has no
// triangulable peak; `found` keeps whatever was matched up to then.
bool MatchCorners(const SecondViewInput& in, const ClickedView& view0,
                  const NccOptions& ncc_options, const TriangulationOptions& triangulation,
                  SecondViewCandidate& cand, CandidateMatches& found) {
  const SlamMap& map = *in.map;
  const Keyframe* kf0 = view0.keyframe;
  const Keyframe* kf1 = map.FindKeyframe(cand.keyframe);
  const Camera* cam1 = map.FindCamera(kf1->camera_id);
  if (!cam1) {
    cand.message = "keyframe " + std::to_string(cand.keyframe) + ": its camera is not in the map";
    return false;
  }
  const std::filesystem::path path = in.images_dir / kf1->image;
  Result<GrayImage> image1 = LoadGrayImage(path);
  if (!image1) {
    cand.message = image1.error().message;
    return false;
  }
  if (image1->width != cam1->width || image1->height != cam1->height) {
    cand.message = path.string() + ": image is " + std::to_string(image1->width) + "x" +
                   std::to_string(image1->height) + ", its camera " + std::to_string(cam1->width) +
                   "x" + std::to_string(cam1->height);
    return false;
  }
  const Rigid3d cam1_from_cam0 = kf1->cam_from_world * kf0->cam_from_world.inverse();
  for (int i = 0; i < 4; ++i) {
    NccOptions ncc = ncc_options;
    if (in.max_depth[i] > 0) ncc.min_depth = in.min_depth[i], ncc.max_depth = in.max_depth[i];
    found.matches[i] = MatchAlongEpipolar(*in.image0, *image1, *view0.camera, *cam1, cam1_from_cam0,
                                          in.pixels0[i], ncc);
    std::string why =
        found.matches[i].peaks.empty() ? NameKeyframe(found.matches[i].message, cand.keyframe) : "";
    for (const NccPeak& peak : found.matches[i].peaks) {
      Triangulated t = TriangulateTwoView(*view0.camera, kf0->cam_from_world, in.pixels0[i], *cam1,
                                          kf1->cam_from_world, peak.pixel, triangulation);
      if (!t.ok && why.empty()) why = t.message;
      found.points[i].push_back(t);
    }
    if (std::none_of(found.points[i].begin(), found.points[i].end(),
                     [](const Triangulated& t) { return t.ok; })) {
      cand.message = ClickName(i, in.pixels0[i]) + ": " + why;
      return false;
    }
  }
  return true;
}

// Mean |log| ratio of the points' keyframe-0 depths to the map's prior depths, over the corners
// that have a prior (0 when none has).
double DepthError(const Keyframe& kf0, const std::array<Eigen::Vector3d, 4>& p,
                  const std::array<double, 4>& prior) {
  double error = 0;
  int priors = 0;
  for (int i = 0; i < 4; ++i)
    if (prior[i] > 0) {
      const double z = (kf0.cam_from_world * p[i]).z();
      error += std::abs(std::log(z / prior[i]));
      ++priors;
    }
  if (priors) error /= priors;
  return error;
}

// Tries every combination of the corners' peaks in candidate c (at most max_peaks^4) and keeps,
// in `solutions`, those whose four points form the CAD quadrilateral up to a similarity.
void CombinePeaks(const SecondViewInput& in, const Keyframe& kf0, std::size_t c,
                  const CandidateMatches& found, const SecondViewOptions& o,
                  SecondViewCandidate& cand, std::vector<Solution>& solutions) {
  const double cad_size = MaxPairwiseDistance(in.cad_points);
  const std::array<std::vector<Triangulated>, 4>& points = found.points;
  std::array<int, 4> pick{};
  double best_rel = 1e300, best_worst_m = 0;
  int best_worst = 0;  // the corner farthest off in the best combination
  while (true) {
    bool usable = true;
    std::array<Eigen::Vector3d, 4> p;
    for (int i = 0; i < 4; ++i) {
      usable &= points[i][pick[i]].ok;
      p[i] = points[i][pick[i]].point_in_world;
    }
    if (usable) {
      ++cand.combinations;
      const std::vector<Eigen::Vector3d> a(p.begin(), p.end()),
          b(in.cad_points.begin(), in.cad_points.end());
      if (const auto horn = EstimateSimilarityHorn(a, b)) {
        double sum = 0, worst_m = 0;
        int worst = 0;
        for (int i = 0; i < 4; ++i) {
          const double e2 = (*horn * p[i] - in.cad_points[i]).squaredNorm();
          sum += e2;
          if (e2 > worst_m * worst_m) worst_m = std::sqrt(e2), worst = i;
        }
        const double rel = std::sqrt(sum / 4) / cad_size;
        if (rel < best_rel) best_rel = rel, best_worst = worst, best_worst_m = worst_m;
        if (rel <= o.max_quad_residual_rel)
          solutions.push_back({c, pick, p, rel, DepthError(kf0, p, in.prior_depth), 0});
      }
    }
    int i = 0;
    while (i < 4 && ++pick[i] >= static_cast<int>(points[i].size())) pick[i++] = 0;
    if (i == 4) break;
  }
  if (best_rel > o.max_quad_residual_rel)
    cand.message =
        "no combination of the corners' matches forms the clicked quadrilateral (best residual " +
        Fixed(100 * best_rel, 1) + " % of its size, at most " +
        Fixed(100 * o.max_quad_residual_rel, 1) +
        " %; farthest off: " + ClickName(best_worst, in.pixels0[best_worst]) + ", " +
        Fixed(best_worst_m, 2) + " m from its CAD corner)";
}

// Votes: a solution is supported by every other candidate with a solution that puts the four
// corners at the same place.
void CountSupport(std::vector<Solution>& solutions, double agreement_rel) {
  for (Solution& s : solutions) {
    const double tol = agreement_rel * MaxPairwiseDistance(s.points);
    std::vector<std::size_t> agreeing;
    for (const Solution& t : solutions) {
      if (t.candidate == s.candidate) continue;
      bool same = true;
      for (int i = 0; i < 4; ++i) same &= (s.points[i] - t.points[i]).norm() <= tol;
      if (same && std::find(agreeing.begin(), agreeing.end(), t.candidate) == agreeing.end())
        agreeing.push_back(t.candidate);
    }
    s.support = static_cast<int>(agreeing.size());
  }
}

// Ranks the solutions (most support, better-ranked candidate, depth agreement, residual), marks
// each candidate with its best one, and reports the winner's matches and points.
void ReportBest(std::vector<Solution>& solutions, const std::vector<CandidateMatches>& found,
                SecondViewChoice& out) {
  const auto better = [](const Solution& a, const Solution& b) {
    if (a.support != b.support) return a.support > b.support;
    if (a.candidate != b.candidate) return a.candidate < b.candidate;
    if (a.depth_error != b.depth_error) return a.depth_error < b.depth_error;
    return a.residual_rel < b.residual_rel;
  };
  std::sort(solutions.begin(), solutions.end(), better);
  for (auto it = solutions.rbegin(); it != solutions.rend(); ++it) {  // best last: it wins
    SecondViewCandidate& c = out.candidates[it->candidate];
    c.consistent = true;
    c.quad_residual_rel = it->residual_rel;
    c.support = it->support;
  }
  const Solution& best = solutions.front();
  out.chosen = best.candidate;
  out.peak_used = best.peak;
  for (int i = 0; i < 4; ++i) {
    NccMatch m = found[best.candidate].matches[i];
    const NccPeak& peak = m.peaks[best.peak[i]];
    m.pixel = peak.pixel;
    m.score = peak.score;
    m.ok = true;
    m.message.clear();
    out.matches[i] = m;
    out.triangulated[i] = found[best.candidate].points[i][best.peak[i]];
  }
  out.ok = true;
}

}  // namespace

Status SecondViewOptions::Check() const {
  if (max_candidates < 1) return Error{"second view: max_candidates must be at least 1"};
  if (min_shared_points < 0) return Error{"second view: min_shared_points must not be negative"};
  if (!(min_baseline_ratio >= 0 && max_baseline_ratio > min_baseline_ratio))
    return Error{"second view: need 0 <= min_baseline_ratio < max_baseline_ratio"};
  if (!(max_quad_residual_rel > 0) || !(agreement_rel > 0))
    return Error{"second view: max_quad_residual_rel and agreement_rel must be positive"};
  return Ok{};
}

std::vector<SecondViewCandidate> RankSecondViews(const SlamMap& map, std::int64_t kf0_id,
                                                 const SecondViewOptions& o) {
  const Status valid = o.Check();  // no message channel: bad options are the caller's error
  PLUMBLINE_CHECK(valid.ok(), valid.error().message);
  std::unordered_map<std::int64_t, std::size_t> index;
  for (std::size_t k = 0; k < map.keyframes.size(); ++k) index[map.keyframes[k].id] = k;
  const auto it0 = index.find(kf0_id);
  if (it0 == index.end()) return {};
  const Keyframe& kf0 = map.keyframes[it0->second];
  std::vector<int> shared(map.keyframes.size(), 0);
  std::vector<double> depths;
  std::vector<std::size_t> seen;
  for (const MapPoint& p : map.points) {
    bool in0 = false;
    for (const Observation& ob : p.observations) in0 |= ob.keyframe_id == kf0_id;
    if (!in0) continue;
    const double z = (kf0.cam_from_world * p.position).z();
    if (z > 0) depths.push_back(z);
    seen.clear();
    for (const Observation& ob : p.observations) {
      const auto it = index.find(ob.keyframe_id);
      if (it == index.end() || it->second == it0->second) continue;
      if (std::find(seen.begin(), seen.end(), it->second) != seen.end()) continue;
      seen.push_back(it->second);
      ++shared[it->second];
    }
  }
  double median_depth = 0;
  if (!depths.empty()) {
    std::nth_element(depths.begin(), depths.begin() + depths.size() / 2, depths.end());
    median_depth = depths[depths.size() / 2];
  }
  const Eigen::Vector3d c0 = kf0.cam_from_world.Center();
  std::vector<SecondViewCandidate> all;
  for (std::size_t k = 0; k < map.keyframes.size(); ++k) {
    if (k == it0->second) continue;
    SecondViewCandidate c;
    c.keyframe = map.keyframes[k].id;
    c.shared_points = shared[k];
    const double baseline = (map.keyframes[k].cam_from_world.Center() - c0).norm();
    c.baseline_ratio = median_depth > 0 ? baseline / median_depth : 0;
    all.push_back(c);
  }
  const auto order = [&](std::int64_t id) {
    const long d = static_cast<long>(index.at(id)) - static_cast<long>(it0->second);
    return d > 0 ? 2 * d - 1 : -2 * d;  // next, previous, second next, ...
  };
  std::vector<SecondViewCandidate> ranked;
  for (const SecondViewCandidate& c : all)
    if (c.shared_points >= std::max(1, o.min_shared_points) &&
        c.baseline_ratio >= o.min_baseline_ratio && c.baseline_ratio <= o.max_baseline_ratio)
      ranked.push_back(c);
  if (ranked.empty())
    for (const SecondViewCandidate& c : all)
      if (c.shared_points > 0 && c.baseline_ratio > 0) ranked.push_back(c);
  const bool by_overlap = !ranked.empty();
  if (!by_overlap) ranked = all;
  std::stable_sort(ranked.begin(), ranked.end(),
                   [&](const SecondViewCandidate& a, const SecondViewCandidate& b) {
                     if (by_overlap && a.shared_points != b.shared_points)
                       return a.shared_points > b.shared_points;
                     return order(a.keyframe) < order(b.keyframe);
                   });
  if (ranked.size() > static_cast<std::size_t>(o.max_candidates)) ranked.resize(o.max_candidates);
  return ranked;
}

SecondViewChoice ChooseSecondView(const SecondViewInput& in, const SecondViewOptions& o,
                                  const NccOptions& ncc_options,
                                  const TriangulationOptions& triangulation) {
  SecondViewChoice out;
  for (const Status& s : {o.Check(), ncc_options.Check(), triangulation.Check()}) {
    if (s) continue;
    out.message = s.error().message;
    return out;
  }
  const SlamMap& map = *in.map;
  const Keyframe* kf0 = map.FindKeyframe(in.keyframe0);
  const Camera* cam0 = kf0 ? map.FindCamera(kf0->camera_id) : nullptr;
  if (!kf0 || !cam0) {
    out.message = "keyframe " + std::to_string(in.keyframe0) + " or its camera is not in the map";
    return out;
  }
  out.candidates = RankSecondViews(map, in.keyframe0, o);
  if (out.candidates.empty()) {
    out.message = "the map has no other keyframe to match the clicks into";
    return out;
  }
  std::vector<Solution> solutions;
  // Per candidate: its matches and triangulations, kept for the one chosen.
  std::vector<CandidateMatches> found(out.candidates.size());
  for (std::size_t c = 0; c < out.candidates.size(); ++c)
    if (MatchCorners(in, {kf0, cam0}, ncc_options, triangulation, out.candidates[c], found[c]))
      CombinePeaks(in, *kf0, c, found[c], o, out.candidates[c], solutions);
  if (solutions.empty()) {
    out.message = "no second keyframe gave four matches that form the clicked CAD corners:";
    for (const SecondViewCandidate& c : out.candidates)
      out.message += " keyframe " + std::to_string(c.keyframe) + ": " +
                     (c.message.empty() ? "no match" : c.message) + ";";
    out.message.pop_back();
    return out;
  }
  CountSupport(solutions, o.agreement_rel);
  ReportBest(solutions, found, out);
  return out;
}

}  // namespace plumbline
