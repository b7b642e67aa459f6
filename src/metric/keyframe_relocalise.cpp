#include "plumbline/metric/keyframe_relocalise.hpp"
#include "plumbline/metric/register_project.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

#include "plumbline/cad/visibility.hpp"
#include "plumbline/registration/pose_from_four.hpp"
#include "plumbline/slam/map_parts.hpp"
#include "plumbline/spatial/query.hpp"

namespace plumbline {
namespace {

using Quad = std::array<Eigen::Vector2d, 4>;

Eigen::Vector2d Centre(const Quad& q) { return 0.25 * (q[0] + q[1] + q[2] + q[3]); }

bool Same(const Quad& detected, const Quad& outline, const KeyframeCheckOptions& o) {
  return OutlineMatches(detected, outline, o.match_centre_fraction, o.match_area_ratio);
}

// How well a placement of the run explains its images: per keyframe, the CAD windows it would
// show whole that a detection matches, minus the detections no CAD window explains, minus half the
// windows it would show that nothing matches.
double Score(const SpatialDatabase& db, const std::vector<ElementFace>& windows,
             const std::vector<std::size_t>& run,
             const std::vector<std::vector<DetectedWindow>>& detections,
             const std::vector<Rigid3d>& poses, const KeyframeCheckOptions& o) {
  double score = 0;
  for (std::size_t i = 0; i < run.size(); ++i) {
    const Camera& cam = db.CameraOf(run[i]);
    const Rigid3d& pose = poses[i];
    const Eigen::Vector3d centre = pose.Center();
    const KeyframeView view(pose, cam);
    std::vector<Quad> whole, any;
    for (const ElementFace& w : windows) {
      if (w.normal.dot(centre - w.centre) <= 0) continue;  // seen from behind
      Quad q;
      bool in_front = true;
      int inside = 0;
      for (int c = 0; c < 4; ++c) {
        const Eigen::Vector3d p = pose * w.corners[c];
        if (p.z() <= 0) in_front = false;
        const auto px = cam.Project(p);
        if (px) q[c] = *px, inside += cam.IsInside(*px);
      }
      if (!in_front || inside == 0) continue;
      if (!Unoccluded(db.scene(), view, w.centre + 0.02 * w.normal, {.occlusion_margin_m = 0.02}))
        continue;
      any.push_back(q);
      if (inside == 4) whole.push_back(q);
    }
    int matched = 0;
    for (const Quad& q : whole)
      matched += std::any_of(detections[i].begin(), detections[i].end(),
                             [&](const DetectedWindow& d) { return Same(d.corners, q, o); });
    int unexplained = 0;
    for (const DetectedWindow& d : detections[i])
      unexplained += std::none_of(any.begin(), any.end(),
                                  [&](const Quad& q) { return Same(d.corners, q, o); });
    score += matched - unexplained - 0.5 * (static_cast<int>(whole.size()) - matched);
  }
  return score;
}

// The windows of the run matched under a placement: (keyframe in the run, detection centre, CAD
// window centre). Centres, not corners: as-built windows differ in size from the design (the paper
// site's are 18 cm wider), and corners would pull the depth; centres do not move with the size.
struct CentreMatch {
  std::size_t i;
  Eigen::Vector2d pixel;
  Eigen::Vector3d in_cad;
};
std::vector<CentreMatch> MatchedCentres(const SpatialDatabase& db,
                                        const std::vector<ElementFace>& windows,
                                        const std::vector<std::size_t>& run,
                                        const std::vector<std::vector<DetectedWindow>>& detections,
                                        const std::vector<Rigid3d>& poses,
                                        const KeyframeCheckOptions& o) {
  std::vector<CentreMatch> out;
  for (std::size_t i = 0; i < run.size(); ++i) {
    const Camera& cam = db.CameraOf(run[i]);
    for (const ElementFace& w : windows) {
      if (w.normal.dot(poses[i].Center() - w.centre) <= 0) continue;
      Quad q;
      bool ok = true;
      for (int c = 0; c < 4 && ok; ++c) {
        const auto px = cam.Project(poses[i] * w.corners[c]);
        ok = px && cam.IsInside(*px);
        if (px) q[c] = *px;
      }
      if (!ok) continue;
      for (const DetectedWindow& d : detections[i])
        if (Same(d.corners, q, o)) {
          out.push_back({i, Centre(d.corners), w.centre});
          break;
        }
    }
  }
  return out;
}

// Gauss-Newton on the run's correction (6 parameters, numeric Jacobian): the CAD window centres
// through each keyframe's corrected pose onto the detected centres.
Rigid3d RefineCorrection(const SpatialDatabase& db, const std::vector<std::size_t>& run,
                         const ProjectData& p, Rigid3d correction,
                         const std::vector<CentreMatch>& matches) {
  if (matches.size() < 3) return correction;
  auto residuals = [&](const Rigid3d& d) {
    Eigen::VectorXd r(2 * matches.size());
    for (std::size_t m = 0; m < matches.size(); ++m) {
      const auto px =
          db.CameraOf(run[matches[m].i])
              .Project(p.keyframe_cam_from_cad[run[matches[m].i]] * d * matches[m].in_cad);
      const Eigen::Vector2d e =
          px ? Eigen::Vector2d(*px - matches[m].pixel) : Eigen::Vector2d(1e3, 1e3);
      r.segment<2>(2 * m) = e;
    }
    return r;
  };
  auto perturbed = [](const Rigid3d& d, const Eigen::Matrix<double, 6, 1>& x) {
    Rigid3d out = d;
    const Eigen::Vector3d w = x.head<3>();
    if (w.norm() > 0)
      out.rotation = (d.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized())))
                         .normalized();
    out.translation = d.translation + x.tail<3>();
    return out;
  };
  for (int iteration = 0; iteration < 10; ++iteration) {
    const Eigen::VectorXd r0 = residuals(correction);
    Eigen::MatrixXd J(r0.size(), 6);
    for (int c = 0; c < 6; ++c) {
      Eigen::Matrix<double, 6, 1> x = Eigen::Matrix<double, 6, 1>::Zero();
      x[c] = c < 3 ? 1e-6 : 1e-5;
      J.col(c) = (residuals(perturbed(correction, x)) - r0) / x[c];
    }
    const Eigen::Matrix<double, 6, 1> step =
        (J.transpose() * J + 1e-9 * Eigen::Matrix<double, 6, 6>::Identity())
            .ldlt()
            .solve(-J.transpose() * r0);
    correction = perturbed(correction, step);
    if (step.norm() < 1e-9) break;
  }
  return correction;
}

// The excluded keyframes by group, map order within each: excluded runs that share map points are
// one SfM component placed wrong, and are moved together.
std::map<int, std::vector<std::size_t>> ExcludedGroups(const ProjectData& p,
                                                       const KeyframeCheckReport& checked) {
  const std::size_t n = p.map.keyframes.size();
  std::vector<int> group(n, -1);
  for (std::size_t k = 0; k < n; ++k)
    if (checked.keyframes[k].state == "excluded") group[k] = checked.run[k];
  std::map<std::int64_t, std::size_t> by_id;
  for (std::size_t k = 0; k < n; ++k) by_id[p.map.keyframes[k].id] = k;
  for (bool changed = true; changed;) {
    changed = false;
    for (const MapPoint& point : p.map.points) {
      int lowest = -1;
      for (const Observation& ob : point.observations)
        if (const auto it = by_id.find(ob.keyframe_id); it != by_id.end() && group[it->second] >= 0)
          lowest = lowest < 0 ? group[it->second] : std::min(lowest, group[it->second]);
      if (lowest < 0) continue;
      for (const Observation& ob : point.observations)
        if (const auto it = by_id.find(ob.keyframe_id);
            it != by_id.end() && group[it->second] > lowest) {
          const int from = group[it->second];
          for (int& g : group)
            if (g == from) g = lowest;
          changed = true;
        }
    }
  }
  std::map<int, std::vector<std::size_t>> runs;
  for (std::size_t k = 0; k < n; ++k)
    if (group[k] >= 0) runs[group[k]].push_back(k);
  return runs;
}

using Detections = std::vector<std::vector<DetectedWindow>>;  // per keyframe of a run

// The windows detected in each image of the run; an error names an image that would not load.
Result<Detections> DetectRunWindows(const SpatialDatabase& db, const std::vector<std::size_t>& run,
                                    const WindowDetectorOptions& detector) {
  Detections detections(run.size());
  for (std::size_t i = 0; i < run.size(); ++i) {
    Result<GrayImage> image = LoadGrayImage(db.ImagePath(run[i]));
    if (!image) return image.error();
    detections[i] = DetectWindows(*image, detector);
  }
  return detections;
}

// What re-localising one run works with.
struct RunContext {
  const SpatialDatabase& db;
  const ProjectData& p;                 // db.project()
  const std::vector<std::size_t>& run;  // map order
  const std::vector<ElementFace>& windows;
  const Detections& detections;
  const RelocaliseOptions& o;
};

// The run's keyframe poses under a correction D: new cam_from_cad = old cam_from_cad * D.
std::vector<Rigid3d> CorrectedPoses(const RunContext& c, const Rigid3d& correction) {
  std::vector<Rigid3d> poses;
  for (std::size_t j : c.run) poses.push_back(c.p.keyframe_cam_from_cad[j] * correction);
  return poses;
}

struct Hypothesis {
  Rigid3d correction;
  double score = 0;
  Eigen::Vector3d seed_centre;  // the run's first keyframe's centre under the correction
};

// Hypotheses, best score first: each detection of the seed keyframes (those with the most
// detections) posed on each CAD window.
std::vector<Hypothesis> Hypotheses(const RunContext& c) {
  std::vector<std::size_t> seeds(c.run.size());
  for (std::size_t i = 0; i < c.run.size(); ++i) seeds[i] = i;
  std::stable_sort(seeds.begin(), seeds.end(), [&](std::size_t a, std::size_t b) {
    return c.detections[a].size() > c.detections[b].size();
  });
  seeds.resize(std::min<std::size_t>(seeds.size(), c.o.keyframes_per_run));
  std::vector<Hypothesis> hypotheses;
  for (std::size_t s : seeds) {
    const std::size_t k = c.run[s];
    const Rigid3d& old_pose = c.p.keyframe_cam_from_cad[k];
    for (const DetectedWindow& d : c.detections[s])
      for (const ElementFace& w : c.windows) {
        const PoseFromFourReport pose =
            EstimatePoseFromFour(c.db.CameraOf(k), d.corners, w.corners);
        if (!pose.success || pose.rms_px > c.o.max_pose_rms_px) continue;
        Hypothesis h;
        h.correction = old_pose.inverse() * pose.cam_from_cad;
        h.score =
            Score(c.db, c.windows, c.run, c.detections, CorrectedPoses(c, h.correction), c.o.check);
        h.seed_centre = (c.p.keyframe_cam_from_cad[c.run[0]] * h.correction).Center();
        hypotheses.push_back(h);
      }
  }
  std::sort(hypotheses.begin(), hypotheses.end(),
            [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; });
  return hypotheses;
}

// Distinct placements, best first: repeated windows tie several of them, and only the check (the
// walls' views at the building's corners) tells them apart.
std::vector<Hypothesis> DistinctPlacements(const std::vector<Hypothesis>& hypotheses,
                                           const RelocaliseOptions& o) {
  std::vector<Hypothesis> distinct;
  for (const Hypothesis& h : hypotheses) {
    if (static_cast<int>(distinct.size()) >= o.candidates) break;
    if (h.score < hypotheses[0].score - o.score_margin) break;
    if (std::any_of(distinct.begin(), distinct.end(), [&](const Hypothesis& d) {
          return (d.seed_centre - h.seed_centre).norm() < 0.5;
        }))
      continue;
    distinct.push_back(h);
  }
  return distinct;
}

// The map points seen by keyframes of the run only: they move with it.
std::vector<std::size_t> OwnPoints(const ProjectData& p, const std::vector<std::size_t>& run,
                                   const std::map<std::int64_t, std::size_t>& index_of) {
  std::vector<bool> in_run(p.map.keyframes.size(), false);
  for (std::size_t k : run) in_run[k] = true;
  std::vector<std::size_t> own_points;
  for (std::size_t i = 0; i < p.map.points.size(); ++i) {
    bool own = !p.map.points[i].observations.empty();
    for (const Observation& ob : p.map.points[i].observations) {
      const auto it = index_of.find(ob.keyframe_id);
      own &= it != index_of.end() && in_run[it->second];
    }
    if (own) own_points.push_back(i);
  }
  return own_points;
}

// A placement that the check on the moved project confirmed.
struct Passed {
  ProjectData moved;
  KeyframeCheckReport check;
  double score;
  int matches;
  double on_model;
  int confirmations;
};

// One placement tried: refined on the matched window centres, the run and its points moved, and
// the whole project checked again.
struct Trial {
  std::string error;         // the check could not run
  bool passed = false;       // every keyframe of the run kept and confirmed: `placement` is set
  bool unconfirmed = false;  // kept, but too few agreements with trusted keyframes
  Passed placement;
};
Trial TryPlacement(const RunContext& c, const Hypothesis& h,
                   const std::vector<std::size_t>& own_points) {
  const ProjectData& p = c.p;
  Trial t;
  const std::vector<CentreMatch> centres = MatchedCentres(
      c.db, c.windows, c.run, c.detections, CorrectedPoses(c, h.correction), c.o.check);
  const Rigid3d correction = RefineCorrection(c.db, c.run, p, h.correction, centres);
  ProjectData moved = p;
  moved.keyframe_checks.clear();
  for (std::size_t k : c.run)
    moved.keyframe_cam_from_cad[k] = p.keyframe_cam_from_cad[k] * correction;
  const Rigid3d points_moved = correction.inverse();
  for (std::size_t i : own_points) moved.point_in_cad[i] = points_moved * p.point_in_cad[i];
  auto moved_db = SpatialDatabase::FromData(moved, c.db.cad());
  if (!moved_db) {
    t.error = moved_db.error().message;
    return t;
  }
  KeyframeCheckOptions check_moved = c.o.check;
  for (std::size_t k : c.run) check_moved.placed_keyframes.push_back(p.map.keyframes[k].id);
  KeyframeCheckReport again = CheckKeyframes(**moved_db, check_moved);
  if (!again.error.empty()) {
    t.error = again.error;
    return t;
  }
  int still_excluded = 0;
  for (std::size_t k : c.run) still_excluded += again.keyframes[k].state == "excluded";
  // Confirmed only by keyframes that were right already: a placement on walls no trusted
  // keyframe sees (the other side of a symmetric building) cannot be told from the truth.
  int confirmations = 0;
  for (std::size_t k : c.run) confirmations += again.trusted_agreements[k];
  if (still_excluded > 0 || confirmations < c.o.min_confirmations) {
    t.unconfirmed = still_excluded == 0;
    return t;
  }
  // The run's own points on the model: a placement one bay along a facade of repeated windows
  // explains the windows as well, but pushes the points next to the building's corner off it.
  int on = 0;
  for (std::size_t i : own_points)
    on += c.db.scene().Closest(moved.point_in_cad[i], c.o.check.point_distance_m).has_value();
  const double on_fraction = own_points.empty() ? 0 : double(on) / own_points.size();
  t.passed = true;
  t.placement = {std::move(moved), std::move(again), h.score, static_cast<int>(centres.size()),
                 on_fraction,      confirmations};
  return t;
}

// Every distinct placement tried; those that passed, most of the run's points on the model first.
struct Placements {
  std::string error;
  std::vector<Passed> passed;
  int tried = 0, unconfirmed = 0;
};
Placements TryPlacements(const RunContext& c, const std::vector<Hypothesis>& distinct,
                         const std::vector<std::size_t>& own_points) {
  Placements out;
  for (const Hypothesis& h : distinct) {
    Trial t = TryPlacement(c, h, own_points);
    if (!t.error.empty()) {
      out.error = t.error;
      return out;
    }
    ++out.tried;
    if (!t.passed) {
      out.unconfirmed += t.unconfirmed;
      continue;
    }
    // Different seeds often refine to the same placement: one entry each.
    const Eigen::Vector3d centre = t.placement.moved.keyframe_cam_from_cad[c.run[0]].Center();
    if (std::any_of(out.passed.begin(), out.passed.end(), [&](const Passed& q) {
          return (q.moved.keyframe_cam_from_cad[c.run[0]].Center() - centre).norm() < 0.25;
        }))
      continue;
    out.passed.push_back(std::move(t.placement));
  }
  std::sort(out.passed.begin(), out.passed.end(),
            [](const Passed& a, const Passed& b) { return a.on_model > b.on_model; });
  return out;
}

// Why no placement won: none passed (none confirmed, or none kept), or the best two are too close.
std::string NoPlacementReason(const Placements& placements) {
  const std::vector<Passed>& passed = placements.passed;
  char buf[200];
  std::snprintf(
      buf, sizeof buf,
      "ambiguous: %zu placements pass the keyframe check, the best two with %.1f %% and %.1f %% "
      "of the run's points on the model",
      passed.size(), passed.empty() ? 0.0 : 100 * passed[0].on_model,
      passed.size() > 1 ? 100 * passed[1].on_model : 0.0);
  return !passed.empty() ? std::string(buf)
         : placements.unconfirmed > 0
             ? "none of the " + std::to_string(placements.tried) +
                   " best placements is confirmed: " + std::to_string(placements.unconfirmed) +
                   " explain its windows, but on walls no trusted keyframe sees (repeated "
                   "facades), so the "
                   "model cannot tell which is right"
             : "none of the " + std::to_string(placements.tried) +
                   " best placements passes the keyframe check";
}

// The winning placement into `project`: the run's poses, their verdicts (relocalised, with the
// check's reason after the move) and the run's own points.
void ApplyPlacement(const RunContext& c, const Placements& placements,
                    const std::vector<std::size_t>& own_points, ProjectData& project) {
  const ProjectData& moved = placements.passed[0].moved;
  const KeyframeCheckReport& again = placements.passed[0].check;
  for (std::size_t k : c.run) {
    project.keyframe_cam_from_cad[k] = moved.keyframe_cam_from_cad[k];
    if (k < project.keyframe_checks.size()) {
      KeyframeCheck check = again.keyframes[k];
      check.state = "relocalised";
      char buf[160];
      std::snprintf(
          buf, sizeof buf,
          "moved %.1f m with its run by %d matched windows (the one of %d placements tried "
          "that passes the check); then: ",
          (c.p.keyframe_cam_from_cad[k].Center() - moved.keyframe_cam_from_cad[k].Center()).norm(),
          placements.passed[0].matches, placements.tried);
      check.reason = buf + again.keyframes[k].reason;
      project.keyframe_checks[k] = check;
    }
  }
  for (std::size_t i : own_points) project.point_in_cad[i] = moved.point_in_cad[i];
}

}  // namespace

RelocaliseReport RelocaliseExcludedRuns(const SpatialDatabase& db,
                                        const KeyframeCheckReport& checked, ProjectData& project,
                                        const RelocaliseOptions& o) {
  RelocaliseReport report;
  if (Status s = o.Check(); !s) {
    report.error = s.error().message;
    return report;
  }
  const ProjectData& p = db.project();
  const std::size_t n = p.map.keyframes.size();
  if (checked.keyframes.size() != n || checked.run.size() != n) {
    report.error = "re-localisation needs the keyframe check of this project";
    return report;
  }
  const std::map<int, std::vector<std::size_t>> runs = ExcludedGroups(p, checked);
  std::vector<ElementFace> windows;
  for (std::size_t e = 0; e < db.cad().elements.size(); ++e)
    if (db.cad().elements[e].type == "IfcWindow")
      windows.push_back(OutwardFace(db, static_cast<int>(e)));
  std::map<std::int64_t, std::size_t> index_of;
  for (std::size_t k = 0; k < n; ++k) index_of[p.map.keyframes[k].id] = k;

  for (const auto& [run_id, run] : runs) {
    RunRelocalisation out;
    for (std::size_t k : run) out.keyframes.push_back(p.map.keyframes[k].id);
    if (static_cast<int>(run.size()) < o.min_run_keyframes || windows.empty()) {
      out.reason = windows.empty() ? "the model has no windows to re-localise against"
                                   : "too short a run to re-localise";
      report.runs.push_back(out);
      continue;
    }
    const Result<Detections> detections = DetectRunWindows(db, run, o.check.detector);
    if (!detections) {
      report.error = detections.error().message;
      return report;
    }
    const RunContext c{db, p, run, windows, *detections, o};
    const std::vector<Hypothesis> hypotheses = Hypotheses(c);
    out.hypotheses = static_cast<int>(hypotheses.size());
    if (hypotheses.empty() || hypotheses[0].score <= 0) {
      out.reason = "no placement of the run explains its windows";
      report.runs.push_back(out);
      continue;
    }
    const std::vector<Hypothesis> distinct = DistinctPlacements(hypotheses, o);
    out.score = distinct[0].score;
    out.runner_up = distinct.size() > 1 ? distinct[1].score : 0;
    const std::vector<std::size_t> own_points = OwnPoints(p, run, index_of);
    const Placements placements = TryPlacements(c, distinct, own_points);
    if (!placements.error.empty()) {
      report.error = placements.error;
      return report;
    }
    const std::vector<Passed>& passed = placements.passed;
    if (passed.empty() ||
        (passed.size() > 1 && passed[0].on_model - passed[1].on_model < o.min_point_margin)) {
      out.reason = NoPlacementReason(placements);
      report.runs.push_back(out);
      continue;
    }
    ApplyPlacement(c, placements, own_points, project);
    out.relocalised = true;
    out.score = passed[0].score;
    out.reason = "relocalised: " + std::to_string(run.size()) + " keyframes moved together";
    report.keyframes_relocalised += static_cast<int>(run.size());
    report.runs.push_back(out);
  }
  return report;
}

namespace {

// The check and, where it excluded runs, their re-localisation.
ModelCheckReport CheckOnce(ProjectData& project, const CadModel& cad,
                           const KeyframeCheckOptions& check) {
  ModelCheckReport out;
  auto db = SpatialDatabase::FromData(project, cad);
  if (!db) {
    out.error = db.error().message;
    return out;
  }
  out.check = CheckKeyframes(**db, check);
  if (!out.check.error.empty()) {
    out.error = out.check.error;
    return out;
  }
  project.keyframe_checks = out.check.keyframes;
  if (out.check.excluded > 0) {
    RelocaliseOptions relocalise;
    relocalise.check = check;
    relocalise.check.progress = nullptr;
    out.relocalise = RelocaliseExcludedRuns(**db, out.check, project, relocalise);
  }
  out.counts = {{"agrees", 0}, {"undecided", 0}, {"excluded", 0}, {"relocalised", 0}};
  for (const KeyframeCheck& c : project.keyframe_checks) ++out.counts[c.state];
  return out;
}

}  // namespace

ModelCheckReport CheckAgainstModel(ProjectData& project, const CadModel& cad,
                                   const KeyframeCheckOptions& check,
                                   const RegistrationAgain& again) {
  ModelCheckReport out = CheckOnce(project, cad, check);
  if (!out.error.empty() || out.check.excluded == 0 || !again.input) return out;
  // Registered again on the keyframes the check kept as they were (a relocalised one's map pose
  // is as wrong as an excluded one's).
  std::vector<bool> keep(project.map.keyframes.size());
  int left_out = 0;
  for (std::size_t k = 0; k < keep.size(); ++k) {
    keep[k] = out.check.keyframes[k].state != "excluded";
    left_out += !keep[k];
  }
  const SlamMap kept = SubMap(project.map, keep);
  RegistrationInput input = *again.input;
  input.map = &kept;
  RegistrationReport report = RegisterMap(input, again.options);
  if (!report.success) return out;  // the first registration stands, with its check
  // Its parts are those of the whole map, as the first registration reported them.
  const std::vector<int> parts = KeyframeParts(project.map);
  report.map_parts = PartCount(parts);
  for (std::size_t k = 0; k < parts.size(); ++k)
    if (project.map.keyframes[k].id == report.keyframe0)
      report.part_keyframes = static_cast<int>(std::count(parts.begin(), parts.end(), parts[k]));
  ProjectData moved = project;
  moved.registration = RecordOfRegistration(report);
  ApplyRegistration(moved);
  KeyframeCheckOptions trusted = check;
  trusted.trusted_keyframes = {report.keyframe0, report.keyframe1};
  ModelCheckReport second = CheckOnce(moved, cad, trusted);
  if (!second.error.empty()) return out;
  project = std::move(moved);
  second.registered_again = true;
  second.registered_again_without = left_out;
  second.registration = std::move(report);
  return second;
}

}  // namespace plumbline
