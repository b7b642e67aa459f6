#include "plumbline/metric/keyframe_relocalise.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>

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
double Score(const SpatialDatabase& db, const std::vector<ElementFace>& windows, const std::vector<std::size_t>& run,
             const std::vector<std::vector<DetectedWindow>>& detections, const std::vector<Rigid3d>& poses,
             const KeyframeCheckOptions& o) {
  double score = 0;
  for (std::size_t i = 0; i < run.size(); ++i) {
    const Camera& cam = db.CameraOf(run[i]);
    const Rigid3d& pose = poses[i];
    const Eigen::Vector3d centre = pose.Center();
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
      const Eigen::Vector3d to = w.centre + 0.02 * w.normal - centre;
      if (db.scene().Occluded(centre, to, 0.0, to.norm() - 0.02)) continue;
      any.push_back(q);
      if (inside == 4) whole.push_back(q);
    }
    int matched = 0;
    for (const Quad& q : whole)
      matched += std::any_of(detections[i].begin(), detections[i].end(),
                             [&](const DetectedWindow& d) { return Same(d.corners, q, o); });
    int unexplained = 0;
    for (const DetectedWindow& d : detections[i])
      unexplained += std::none_of(any.begin(), any.end(), [&](const Quad& q) { return Same(d.corners, q, o); });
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
std::vector<CentreMatch> MatchedCentres(const SpatialDatabase& db, const std::vector<ElementFace>& windows,
                                        const std::vector<std::size_t>& run,
                                        const std::vector<std::vector<DetectedWindow>>& detections,
                                        const std::vector<Rigid3d>& poses, const KeyframeCheckOptions& o) {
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
Rigid3d RefineCorrection(const SpatialDatabase& db, const std::vector<std::size_t>& run, const ProjectData& p,
                         Rigid3d correction, const std::vector<CentreMatch>& matches) {
  if (matches.size() < 3) return correction;
  auto residuals = [&](const Rigid3d& d) {
    Eigen::VectorXd r(2 * matches.size());
    for (std::size_t m = 0; m < matches.size(); ++m) {
      const auto px = db.CameraOf(run[matches[m].i]).Project(p.keyframe_cam_from_cad[run[matches[m].i]] * d * matches[m].in_cad);
      const Eigen::Vector2d e = px ? Eigen::Vector2d(*px - matches[m].pixel) : Eigen::Vector2d(1e3, 1e3);
      r.segment<2>(2 * m) = e;
    }
    return r;
  };
  auto perturbed = [](const Rigid3d& d, const Eigen::Matrix<double, 6, 1>& x) {
    Rigid3d out = d;
    const Eigen::Vector3d w = x.head<3>();
    if (w.norm() > 0) out.rotation = (d.rotation * Eigen::Quaterniond(Eigen::AngleAxisd(w.norm(), w.normalized()))).normalized();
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
    const Eigen::Matrix<double, 6, 1> step = (J.transpose() * J + 1e-9 * Eigen::Matrix<double, 6, 6>::Identity()).ldlt().solve(-J.transpose() * r0);
    correction = perturbed(correction, step);
    if (step.norm() < 1e-9) break;
  }
  return correction;
}

}  // namespace

RelocaliseReport RelocaliseExcludedRuns(const SpatialDatabase& db, const KeyframeCheckReport& checked,
                                        ProjectData& project, const RelocaliseOptions& o) {
  RelocaliseReport report;
  const ProjectData& p = db.project();
  const std::size_t n = p.map.keyframes.size();
  if (checked.keyframes.size() != n || checked.run.size() != n) {
    report.error = "re-localisation needs the keyframe check of this project";
    return report;
  }
  // Excluded runs that share map points are one SfM component placed wrong: moved together.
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
        if (const auto it = by_id.find(ob.keyframe_id); it != by_id.end() && group[it->second] > lowest) {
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
  std::vector<ElementFace> windows;
  for (std::size_t e = 0; e < db.cad().elements.size(); ++e)
    if (db.cad().elements[e].type == "IfcWindow") windows.push_back(OutwardFace(db, static_cast<int>(e)));
  std::map<std::int64_t, std::size_t> index_of;
  for (std::size_t k = 0; k < n; ++k) index_of[p.map.keyframes[k].id] = k;

  for (const auto& [run_id, run] : runs) {
    RunRelocalisation out;
    for (std::size_t k : run) out.keyframes.push_back(p.map.keyframes[k].id);
    if (static_cast<int>(run.size()) < o.min_run_keyframes || windows.empty()) {
      out.reason = windows.empty() ? "the model has no windows to re-localise against" : "too short a run to re-localise";
      report.runs.push_back(out);
      continue;
    }
    std::vector<std::vector<DetectedWindow>> detections(run.size());
    for (std::size_t i = 0; i < run.size(); ++i) {
      Result<GrayImage> image = LoadGrayImage(db.ImagePath(run[i]));
      if (!image) {
        report.error = image.error().message;
        return report;
      }
      detections[i] = DetectWindows(*image, o.check.detector);
    }
    std::vector<std::size_t> seeds(run.size());
    for (std::size_t i = 0; i < run.size(); ++i) seeds[i] = i;
    std::stable_sort(seeds.begin(), seeds.end(),
                     [&](std::size_t a, std::size_t b) { return detections[a].size() > detections[b].size(); });
    seeds.resize(std::min<std::size_t>(seeds.size(), o.keyframes_per_run));

    // Hypotheses: D with new cam_from_cad = old cam_from_cad * D for every keyframe of the run.
    struct Hypothesis {
      Rigid3d correction;
      double score = 0;
      Eigen::Vector3d seed_centre;
    };
    std::vector<Hypothesis> hypotheses;
    for (std::size_t s : seeds) {
      const std::size_t k = run[s];
      const Rigid3d& old_pose = p.keyframe_cam_from_cad[k];
      for (const DetectedWindow& d : detections[s])
        for (const ElementFace& w : windows) {
          const PoseFromFourReport pose = EstimatePoseFromFour(db.CameraOf(k), d.corners, w.corners);
          if (!pose.success || pose.rms_px > o.max_pose_rms_px) continue;
          Hypothesis h;
          h.correction = old_pose.inverse() * pose.cam_from_cad;
          std::vector<Rigid3d> poses;
          for (std::size_t j : run) poses.push_back(p.keyframe_cam_from_cad[j] * h.correction);
          h.score = Score(db, windows, run, detections, poses, o.check);
          h.seed_centre = (p.keyframe_cam_from_cad[run[0]] * h.correction).Center();
          hypotheses.push_back(h);
        }
    }
    out.hypotheses = static_cast<int>(hypotheses.size());
    std::sort(hypotheses.begin(), hypotheses.end(), [](const Hypothesis& a, const Hypothesis& b) { return a.score > b.score; });
    if (hypotheses.empty() || hypotheses[0].score <= 0) {
      out.reason = "no placement of the run explains its windows";
      report.runs.push_back(out);
      continue;
    }
    // Distinct placements, best first: repeated windows tie several of them, and only the check
    // (the walls' views at the building's corners) tells them apart.
    std::vector<Hypothesis> distinct;
    for (const Hypothesis& h : hypotheses) {
      if (static_cast<int>(distinct.size()) >= o.candidates) break;
      if (h.score < hypotheses[0].score - o.score_margin) break;
      if (std::any_of(distinct.begin(), distinct.end(), [&](const Hypothesis& d) { return (d.seed_centre - h.seed_centre).norm() < 0.5; }))
        continue;
      distinct.push_back(h);
    }
    out.score = distinct[0].score;
    out.runner_up = distinct.size() > 1 ? distinct[1].score : 0;
    std::vector<bool> in_run(n, false);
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
    struct Passed {
      ProjectData moved;
      KeyframeCheckReport check;
      double score;
      int matches;
      double on_model;
      int confirmations;
    };
    std::vector<Passed> passed;
    int tried = 0, unconfirmed = 0;
    for (const Hypothesis& h : distinct) {
      std::vector<Rigid3d> poses;
      for (std::size_t j : run) poses.push_back(p.keyframe_cam_from_cad[j] * h.correction);
      const std::vector<CentreMatch> centres = MatchedCentres(db, windows, run, detections, poses, o.check);
      const Rigid3d correction = RefineCorrection(db, run, p, h.correction, centres);
      ProjectData moved = p;
      moved.keyframe_checks.clear();
      for (std::size_t k : run) moved.keyframe_cam_from_cad[k] = p.keyframe_cam_from_cad[k] * correction;
      const Rigid3d points_moved = correction.inverse();
      for (std::size_t i : own_points) moved.point_in_cad[i] = points_moved * p.point_in_cad[i];
      auto moved_db = SpatialDatabase::FromData(moved, db.cad());
      if (!moved_db) {
        report.error = moved_db.error().message;
        return report;
      }
      KeyframeCheckOptions check_moved = o.check;
      for (std::size_t k : run) check_moved.placed_keyframes.push_back(p.map.keyframes[k].id);
      const KeyframeCheckReport again = CheckKeyframes(**moved_db, check_moved);
      ++tried;
      if (!again.error.empty()) {
        report.error = again.error;
        return report;
      }
      int still_excluded = 0;
      for (std::size_t k : run) still_excluded += again.keyframes[k].state == "excluded";
      // Confirmed only by keyframes that were right already: a placement on walls no trusted
      // keyframe sees (the other side of a symmetric building) cannot be told from the truth.
      int confirmations = 0;
      for (std::size_t k : run) confirmations += again.trusted_agreements[k];
      if (still_excluded > 0 || confirmations < o.min_confirmations) {
        unconfirmed += still_excluded == 0;
        continue;
      }
      // The run's own points on the model: a placement one bay along a facade of repeated windows
      // explains the windows as well, but pushes the points next to the building's corner off it.
      int on = 0;
      for (std::size_t i : own_points) on += db.scene().Closest(moved.point_in_cad[i], o.check.point_distance_m).has_value();
      const double on_fraction = own_points.empty() ? 0 : double(on) / own_points.size();
      // Different seeds often refine to the same placement: one entry each.
      const Eigen::Vector3d centre = moved.keyframe_cam_from_cad[run[0]].Center();
      if (std::any_of(passed.begin(), passed.end(), [&](const Passed& q) {
            return (q.moved.keyframe_cam_from_cad[run[0]].Center() - centre).norm() < 0.25;
          }))
        continue;
      passed.push_back({std::move(moved), again, h.score, static_cast<int>(centres.size()), on_fraction, confirmations});
    }
    std::sort(passed.begin(), passed.end(), [](const Passed& a, const Passed& b) { return a.on_model > b.on_model; });
    if (passed.empty() || (passed.size() > 1 && passed[0].on_model - passed[1].on_model < o.min_point_margin)) {
      char buf[200];
      std::snprintf(buf, sizeof buf, "ambiguous: %zu placements pass the keyframe check, the best two with %.1f %% and %.1f %% "
                    "of the run's points on the model", passed.size(), passed.empty() ? 0.0 : 100 * passed[0].on_model,
                    passed.size() > 1 ? 100 * passed[1].on_model : 0.0);
      out.reason = !passed.empty() ? std::string(buf)
                   : unconfirmed > 0
                       ? "none of the " + std::to_string(tried) + " best placements is confirmed: " +
                             std::to_string(unconfirmed) +
                             " explain its windows, but on walls no trusted keyframe sees (repeated facades), so the "
                             "model cannot tell which is right"
                       : "none of the " + std::to_string(tried) + " best placements passes the keyframe check";
      report.runs.push_back(out);
      continue;
    }
    const ProjectData& moved = passed[0].moved;
    const KeyframeCheckReport& again = passed[0].check;
    for (std::size_t k : run) {
      project.keyframe_cam_from_cad[k] = moved.keyframe_cam_from_cad[k];
      if (k < project.keyframe_checks.size()) {
        KeyframeCheck c = again.keyframes[k];
        c.state = "relocalised";
        char buf[160];
        std::snprintf(buf, sizeof buf, "moved %.1f m with its run by %d matched windows (the one of %d placements tried "
                      "that passes the check); then: ",
                      (p.keyframe_cam_from_cad[k].Center() - moved.keyframe_cam_from_cad[k].Center()).norm(),
                      passed[0].matches, tried);
        c.reason = buf + again.keyframes[k].reason;
        project.keyframe_checks[k] = c;
      }
    }
    for (std::size_t i : own_points) project.point_in_cad[i] = moved.point_in_cad[i];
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
ModelCheckReport CheckOnce(ProjectData& project, const CadModel& cad, const KeyframeCheckOptions& check) {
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

ModelCheckReport CheckAgainstModel(ProjectData& project, const CadModel& cad, const KeyframeCheckOptions& check,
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
  moved.registration = {report.method, report.cad_from_map, RegistrationReportJson(report)};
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
