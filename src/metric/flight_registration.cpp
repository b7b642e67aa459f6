#include "plumbline/metric/flight_registration.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <mutex>
#include <numeric>
#include <random>

#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>
#include <opencv2/imgcodecs.hpp>

#include "plumbline/project/project_paths.hpp"
#include "plumbline/registration/horn.hpp"
#include "plumbline/util/option_rules.hpp"
#include "plumbline/util/parallel.hpp"

namespace plumbline {

FlightRegistrationOptions::FlightRegistrationOptions() {
  // The pairs fix the scale to a fraction of a percent: no multi-start over scale, and a gate
  // that starts near the final one.
  refinement.scale_search_range = 0;
  refinement.initial_gate_m = 0.5;
}

Status FlightRegistrationOptions::Check() const {
  namespace rule = option_rules;
  return rule::FirstError({
      rule::CountAtLeast("keyframes", keyframes, 3),
      rule::CountAtLeast("reference_keyframes", reference_keyframes, 1),
      rule::CountAtLeast("candidates", candidates, 1),
      rule::InOpenRange("descriptor_size_fraction", descriptor_size_fraction, 0, 0.5),
      rule::InRange("ratio", ratio, 0.1, 1.0),
      rule::CountAtLeast("ransac_iterations", ransac_iterations, 1),
      rule::Positive("inlier_m", inlier_m),
      rule::CountAtLeast("min_inliers", min_inliers, 3),
      rule::Fraction("min_inlier_share", min_inlier_share),
      rule::CountAtLeast("min_keyframes", min_keyframes, 1),
      rule::CountAtLeast("min_keyframe_inliers", min_keyframe_inliers, 1),
      rule::CountAtLeast("max_anchors", max_anchors, 3),
      rule::CountAtLeast("threads", threads, 0),
      rule::Within("refinement", refinement.Check()),
  });
}

namespace {

// One keyframe's observed map points, described: row r of `descriptors` is point[r]'s.
struct Described {
  std::vector<std::size_t> point;  // index into the flight's map points
  cv::Mat descriptors;             // CV_32F
  std::string error;               // the image could not be read
};

// A keyframe of a registered flight.
struct Reference {
  const ProjectFlight* flight;
  std::size_t index;  // into flight->map.keyframes
};

// A pair: a point of the new map and the CAD position of a registered point.
struct Pair {
  Eigen::Vector3d in_map, in_cad;
  std::size_t keyframe;  // index into the report's keyframes
};

// `count` indices spread evenly over [0, n).
std::vector<std::size_t> Spread(std::size_t n, int count) {
  std::vector<std::size_t> out;
  const std::size_t k = std::min<std::size_t>(n, static_cast<std::size_t>(count));
  for (std::size_t i = 0; i < k; ++i) out.push_back(k == 1 ? 0 : i * (n - 1) / (k - 1));
  out.erase(std::unique(out.begin(), out.end()), out.end());
  return out;
}

// Per keyframe of `map`, its observations: (point index, pixel).
std::vector<std::vector<std::pair<std::size_t, Eigen::Vector2d>>> ObservationsByKeyframe(
    const SlamMap& map) {
  std::unordered_map<std::int64_t, std::size_t> index_of;
  for (std::size_t k = 0; k < map.keyframes.size(); ++k) index_of[map.keyframes[k].id] = k;
  std::vector<std::vector<std::pair<std::size_t, Eigen::Vector2d>>> out(map.keyframes.size());
  for (std::size_t p = 0; p < map.points.size(); ++p)
    for (const Observation& o : map.points[p].observations)
      if (const auto it = index_of.find(o.keyframe_id); it != index_of.end())
        out[it->second].emplace_back(p, o.pixel);
  return out;
}

// SIFT descriptors of one image at its observed points, upright, all of one size: the maps'
// points are image corners, found again in every flight, so both sides describe the same places.
Described Describe(const std::filesystem::path& image,
                   const std::vector<std::pair<std::size_t, Eigen::Vector2d>>& observed,
                   double size_fraction) {
  Described d;
  const cv::Mat grey = cv::imread(image.string(), cv::IMREAD_GRAYSCALE);
  if (grey.empty()) {
    d.error = image.string() + ": missing or not a readable image";
    return d;
  }
  const float size = static_cast<float>(size_fraction * grey.cols);
  std::vector<cv::KeyPoint> keypoints;
  for (std::size_t i = 0; i < observed.size(); ++i) {
    const Eigen::Vector2d& px = observed[i].second;
    if (px.x() < size || px.y() < size || px.x() >= grey.cols - size || px.y() >= grey.rows - size)
      continue;
    keypoints.emplace_back(cv::Point2f(static_cast<float>(px.x()), static_cast<float>(px.y())),
                           size, 0.0f, 0.0f, 0, static_cast<int>(i));
  }
  if (keypoints.empty()) return d;
  cv::SIFT::create()->compute(grey, keypoints, d.descriptors);
  // compute() may drop or reorder keypoints: class_id says which observation each row is.
  for (const cv::KeyPoint& k : keypoints) d.point.push_back(observed[k.class_id].first);
  return d;
}

// Ratio-test matches of `query` against the index of a registered keyframe: (query row, row).
using Matches = std::vector<std::pair<int, int>>;
Matches RatioMatches(cv::flann::Index& index, const Described& query, double ratio) {
  Matches out;
  if (query.descriptors.rows == 0) return out;
  cv::Mat indices, distances;
  index.knnSearch(query.descriptors, indices, distances, 2, cv::flann::SearchParams(64));
  for (int q = 0; q < indices.rows; ++q) {
    // FLANN's L2 distances are squared: the ratio test compares their square roots.
    const float d0 = distances.at<float>(q, 0), d1 = distances.at<float>(q, 1);
    if (indices.at<int>(q, 1) < 0 || d0 >= ratio * ratio * d1) continue;
    out.emplace_back(q, indices.at<int>(q, 0));
  }
  return out;
}

// RANSAC over 3-point Horn (seeded), then Horn on the inliers of the best, twice.
std::optional<Sim3d> RobustSimilarity(const std::vector<Pair>& pairs,
                                      const FlightRegistrationOptions& o,
                                      std::vector<bool>* inlier) {
  const std::size_t n = pairs.size();
  if (n < 3) return std::nullopt;
  std::mt19937_64 rng(o.seed);
  std::uniform_int_distribution<std::size_t> pick(0, n - 1);
  const auto count = [&](const Sim3d& s, std::vector<bool>* in) {
    int c = 0;
    for (std::size_t i = 0; i < n; ++i) {
      const bool agree = (s * pairs[i].in_map - pairs[i].in_cad).norm() < o.inlier_m;
      c += agree;
      if (in) (*in)[i] = agree;
    }
    return c;
  };
  std::optional<Sim3d> best;
  int best_count = 0;
  for (int it = 0; it < o.ransac_iterations; ++it) {
    const std::size_t a = pick(rng), b = pick(rng), c = pick(rng);
    if (a == b || b == c || a == c) continue;
    const auto s = EstimateSimilarityHorn({pairs[a].in_map, pairs[b].in_map, pairs[c].in_map},
                                          {pairs[a].in_cad, pairs[b].in_cad, pairs[c].in_cad});
    if (!s || !(s->scale > 0)) continue;
    if (const int k = count(*s, nullptr); k > best_count) best_count = k, best = s;
  }
  if (!best || best_count < 3) return std::nullopt;
  inlier->assign(n, false);
  for (int round = 0; round < 2; ++round) {
    count(*best, inlier);
    std::vector<Eigen::Vector3d> from, to;
    for (std::size_t i = 0; i < n; ++i)
      if ((*inlier)[i]) from.push_back(pairs[i].in_map), to.push_back(pairs[i].in_cad);
    const auto refit = EstimateSimilarityHorn(from, to);
    if (!refit) break;
    best = refit;
  }
  count(*best, inlier);
  return best;
}

void Progress(const FlightRegistrationOptions& o, const char* stage, int done, int total) {
  if (o.progress) o.progress(stage, done, total);
}

// The registered keyframes that their checks kept, of every registered flight, spread evenly.
std::vector<Reference> References(const ProjectData& project, int count) {
  std::vector<Reference> all;
  std::vector<const ProjectFlight*> flights{&project};
  for (const ProjectFlight& f : project.other_flights) flights.push_back(&f);
  for (const ProjectFlight* f : flights) {
    if (!f->registered) continue;
    for (std::size_t k = 0; k < f->map.keyframes.size(); ++k)
      if (f->keyframe_checks.empty() || f->keyframe_checks[k].state != "excluded")
        all.push_back({f, k});
  }
  std::vector<Reference> refs;
  for (std::size_t i : Spread(all.size(), count)) refs.push_back(all[i]);
  return refs;
}

}  // namespace

namespace {

// Both sides' descriptors, in parallel: the registered keyframes' and the new flight's.
struct BothSides {
  std::vector<Described> refs, mine;
};
BothSides DescribeBoth(const std::vector<Reference>& refs, const std::vector<std::size_t>& mine,
                       const std::filesystem::path& project_file, const ProjectFlight& flight,
                       const std::filesystem::path& images_dir, const FlightRegistrationOptions& o,
                       int threads) {
  std::map<const ProjectFlight*, std::vector<std::vector<std::pair<std::size_t, Eigen::Vector2d>>>>
      observed;
  for (const Reference& ref : refs)
    if (!observed.count(ref.flight)) observed[ref.flight] = ObservationsByKeyframe(ref.flight->map);
  const auto my_observed = ObservationsByKeyframe(flight.map);
  BothSides out;
  out.refs.resize(refs.size());
  out.mine.resize(mine.size());
  const int jobs = static_cast<int>(refs.size() + mine.size());
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  ParallelFor(jobs, threads, [&](int j) {
    if (j < static_cast<int>(refs.size())) {
      const Reference& ref = refs[j];
      const Keyframe& k = ref.flight->map.keyframes[ref.index];
      out.refs[j] = Describe(ResolveInputPath(ref.flight->images_dir, project_file) / k.image,
                             observed.at(ref.flight)[ref.index], o.descriptor_size_fraction);
    } else {
      const std::size_t i = mine[j - refs.size()];
      out.mine[j - refs.size()] = Describe(images_dir / flight.map.keyframes[i].image,
                                           my_observed[i], o.descriptor_size_fraction);
    }
    std::lock_guard<std::mutex> lock(progress_mutex);
    Progress(o, "descriptors", ++done, jobs);
  });
  return out;
}

// Every new keyframe against every registered one ([new][registered]); each registered keyframe's
// index is used by one thread only.
std::vector<std::vector<Matches>> MatchAll(const BothSides& d, const FlightRegistrationOptions& o,
                                           int threads) {
  std::vector<std::vector<Matches>> out(d.mine.size(), std::vector<Matches>(d.refs.size()));
  std::atomic<int> done{0};
  std::mutex progress_mutex;
  const int refs = static_cast<int>(d.refs.size());
  ParallelFor(refs, threads, [&](int j) {
    if (d.refs[j].descriptors.rows >= 2) {
      cv::flann::Index index(d.refs[j].descriptors, cv::flann::KDTreeIndexParams(4));
      for (std::size_t i = 0; i < d.mine.size(); ++i)
        out[i][j] = RatioMatches(index, d.mine[i], o.ratio);
    }
    std::lock_guard<std::mutex> lock(progress_mutex);
    Progress(o, "matching", ++done, refs);
  });
  return out;
}

// Each new keyframe's pairs with its best candidates; its match counts into r.keyframes.
std::vector<Pair> PairsOfBestCandidates(const std::vector<Reference>& refs,
                                        const std::vector<std::size_t>& mine,
                                        const ProjectFlight& flight, const BothSides& d,
                                        const std::vector<std::vector<Matches>>& matches,
                                        const FlightRegistrationOptions& o,
                                        FlightRegistrationReport& r) {
  std::vector<Pair> pairs;
  r.keyframes.resize(mine.size());
  for (std::size_t i = 0; i < mine.size(); ++i) {
    FlightKeyframeMatch& m = r.keyframes[i];
    m.keyframe_id = flight.map.keyframes[mine[i]].id;
    m.image = flight.map.keyframes[mine[i]].image;
    std::vector<std::size_t> order(refs.size());
    std::iota(order.begin(), order.end(), std::size_t{0});
    std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      return matches[i][a].size() > matches[i][b].size();
    });
    for (std::size_t c = 0; c < order.size() && c < static_cast<std::size_t>(o.candidates); ++c) {
      const std::size_t j = order[c];
      if (matches[i][j].empty()) break;
      const ProjectFlight& ref = *refs[j].flight;
      m.matched_with.push_back(ref.map.keyframes[refs[j].index].id);
      m.matched_flights.push_back(ref.flight_id);
      for (const auto& [q, t] : matches[i][j])
        pairs.push_back({flight.map.points[d.mine[i].point[q]].position,
                         ref.point_in_cad[d.refs[j].point[t]], i});
      m.matches += static_cast<int>(matches[i][j].size());
    }
  }
  return pairs;
}

// The Ceres refinement against the model, the inlier pairs as anchors (r.cad_from_map the start).
void RefineAgainstModel(const std::vector<Pair>& pairs, const std::vector<bool>& inlier,
                        const ProjectFlight& flight, const RayCaster& scene,
                        const FlightRegistrationOptions& o, FlightRegistrationReport& r) {
  RefineInput input;
  input.scene = &scene;
  std::vector<std::size_t> inliers;
  for (std::size_t p = 0; p < pairs.size(); ++p)
    if (inlier[p]) inliers.push_back(p);
  for (std::size_t i : Spread(inliers.size(), o.max_anchors)) {
    input.anchors_in_map.push_back(pairs[inliers[i]].in_map);
    input.anchors_in_cad.push_back(pairs[inliers[i]].in_cad);
  }
  for (const MapPoint& p : flight.map.points) input.points_in_map.push_back(p.position);
  input.anchor_in_map = input.anchors_in_map.front();
  r.refinement = RefineCadFromMap(input, r.cad_from_map, o.refinement);
  if (!r.refinement.success) {
    r.message = "the refinement against the model failed: " + r.refinement.message;
    return;
  }
  r.refined = true;
  r.cad_from_map = r.refinement.cad_from_map;
  r.success = true;
}

}  // namespace

FlightRegistrationReport RegisterFlightThroughFlights(const ProjectData& project,
                                                      const std::filesystem::path& project_file,
                                                      const ProjectFlight& flight,
                                                      const std::filesystem::path& images_dir,
                                                      const RayCaster& scene,
                                                      const FlightRegistrationOptions& o) {
  FlightRegistrationReport r;
  if (Status s = o.Check(); !s) {
    r.message = s.error().message;
    return r;
  }
  const std::vector<Reference> refs = References(project, o.reference_keyframes);
  if (refs.empty()) {
    r.message = "the project has no registered flight to register this one through";
    return r;
  }
  const std::vector<std::size_t> mine = Spread(flight.map.keyframes.size(), o.keyframes);
  r.reference_keyframes = static_cast<int>(refs.size());
  const int threads = ThreadCount(o.threads);
  const BothSides described =
      DescribeBoth(refs, mine, project_file, flight, images_dir, o, threads);
  for (const Described& d : described.mine)
    if (!d.error.empty()) {
      r.message = d.error;
      return r;
    }
  // A registered flight's image that cannot be read would pass for too little overlap.
  for (std::size_t j = 0; j < refs.size(); ++j)
    if (!described.refs[j].error.empty()) {
      r.message = "registered flight " + std::to_string(refs[j].flight->flight_id) + ": " +
                  described.refs[j].error + " (moved? plumbline relink)";
      return r;
    }
  const std::vector<Pair> pairs =
      PairsOfBestCandidates(refs, mine, flight, described, MatchAll(described, o, threads), o, r);
  r.matches = static_cast<int>(pairs.size());
  std::vector<bool> inlier;
  const auto similarity = RobustSimilarity(pairs, o, &inlier);
  double sum = 0;
  for (std::size_t p = 0; similarity && p < pairs.size(); ++p) {
    if (!inlier[p]) continue;
    ++r.inliers;
    ++r.keyframes[pairs[p].keyframe].inliers;
    sum += (*similarity * pairs[p].in_map - pairs[p].in_cad).squaredNorm();
  }
  for (const FlightKeyframeMatch& m : r.keyframes)
    r.keyframes_agreeing += m.inliers >= o.min_keyframe_inliers;
  r.inlier_share = r.matches ? static_cast<double>(r.inliers) / r.matches : 0;
  const std::string counts = std::to_string(r.inliers) + " of " + std::to_string(r.matches) +
                             " point pairs agree (" + std::to_string(r.keyframes_agreeing) +
                             " of " + std::to_string(mine.size()) + " keyframes with " +
                             std::to_string(o.min_keyframe_inliers) + " or more), against " +
                             std::to_string(refs.size()) + " registered keyframes";
  if (!similarity || r.inliers < o.min_inliers || r.inlier_share < o.min_inlier_share ||
      r.keyframes_agreeing < o.min_keyframes) {
    r.message = "too little overlap with the registered flights: " + counts + "; needed " +
                std::to_string(o.min_inliers) + " pairs, a share of " +
                std::to_string(o.min_inlier_share).substr(0, 4) + " and " +
                std::to_string(o.min_keyframes) +
                " keyframes. Is it the same building, flown over the same facades? Register it by "
                "clicks instead (--clicks FILE)";
    return r;
  }
  r.inlier_rms_m = std::sqrt(sum / r.inliers);
  r.cad_from_map = *similarity;
  if (!o.refine) {
    r.success = true;
    return r;
  }
  RefineAgainstModel(pairs, inlier, flight, scene, o, r);
  return r;
}

}  // namespace plumbline
