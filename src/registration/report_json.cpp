#include <nlohmann/json.hpp>

#include "plumbline/registration/register.hpp"

namespace plumbline {
namespace {

using nlohmann::json;

json SimJson(const Sim3d& s) {
  return {{"scale", s.scale},
          {"rotation_wxyz", {s.rotation.w(), s.rotation.x(), s.rotation.y(), s.rotation.z()}},
          {"translation", {s.translation.x(), s.translation.y(), s.translation.z()}}};
}

}  // namespace

std::string RegistrationReportJson(const RegistrationReport& r) {
  json ncc = json::array(), tri = json::array();
  for (int i = 0; i < 4; ++i) {
    ncc.push_back({{"pixel", {r.matches[i].pixel.x(), r.matches[i].pixel.y()}},
                   {"score", r.matches[i].score},
                   {"second_score", r.matches[i].second_score},
                   {"peaks", r.matches[i].peaks.size()},
                   {"peak_used", r.peak_used[i]}});
    tri.push_back({{"parallax_deg", r.triangulated[i].parallax_deg},
                   {"reprojection_px",
                    {r.triangulated[i].reprojection_error_px.x(),
                     r.triangulated[i].reprojection_error_px.y()}}});
  }
  json second = json::array();
  for (const SecondViewCandidate& c : r.second_view_candidates) {
    json cj = {{"keyframe", c.keyframe},
               {"shared_points", c.shared_points},
               {"baseline_ratio", c.baseline_ratio},
               {"combinations", c.combinations},
               {"consistent", c.consistent},
               {"support", c.support},
               {"chosen", c.keyframe == r.keyframe1}};
    if (c.consistent) cj["quad_residual_rel"] = c.quad_residual_rel;
    if (!c.message.empty()) cj["message"] = c.message;
    second.push_back(cj);
  }
  json j = {{"method", r.method},
            {"cad_from_map", SimJson(r.cad_from_map)},
            {"cad_from_map_paper", SimJson(r.cad_from_map_paper)},
            {"keyframes", {r.keyframe0, r.keyframe1}},
            {"second_keyframe_candidates", second},
            {"map_parts", r.map_parts},
            {"registered_part_keyframes", r.part_keyframes},
            {"timings_ms", r.timings_ms},
            {"residuals",
             {{"p3p_rms_px", r.first_keyframe_pose.rms_px},
              {"p3p_fourth_point_error_px", r.first_keyframe_pose.fourth_point_error_px},
              {"ncc", ncc},
              {"triangulation", tri},
              {"horn_rms_m", r.horn_rms_m}}}};
  if (r.refine.success) {
    j["residuals"]["refined"] = {{"points_used", r.refine.points_used},
                                 {"inliers", r.refine.inliers},
                                 {"median_surface_distance_m", r.refine.median_surface_distance_m},
                                 {"rms_inlier_distance_m", r.refine.rms_inlier_distance_m},
                                 {"click_rms_px_keyframe0", r.refine.click_rms_px_keyframe0},
                                 {"click_rms_px_keyframe1", r.refine.click_rms_px_keyframe1},
                                 {"outer_iterations", r.refine.outer_iterations}};
    j["uncertainty"] = {{"scale_sigma_rel", r.refine.scale_sigma_rel},
                        {"rotation_sigma_deg", r.refine.rotation_sigma_deg},
                        {"translation_sigma_m", r.refine.translation_sigma_m}};
    j["cad_from_map_refined"] = SimJson(r.refine.cad_from_map);
  } else if (!r.refine.message.empty()) {
    j["refine_message"] = r.refine.message;
  }
  return j.dump();
}

}  // namespace plumbline
