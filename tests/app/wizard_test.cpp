// The registration wizard's work without a window (src/app/wizard.hpp) on the tiny site: the
// vertex snap returns the model's own vertex, a run on the site's four clicks registers the map
// as `plumbline register` does (scale and pose against the truth), the residuals and the
// reprojected edges are there to see, and bad clicks or a bad site are messages, not crashes.
#include "wizard.hpp"
#include "wizard_place.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "model_mesh.hpp"
#include "plumbline/eval/registration_truth.hpp"
#include "plumbline/inputs/site.hpp"
#include "plumbline/metric/measure.hpp"
#include "plumbline/spatial/spatial_database.hpp"

namespace plumbline::app {
namespace {

class Wizard : public ::testing::Test {
 protected:
  void SetUp() override {
    auto site = LoadSite(TINY_SITE);
    ASSERT_TRUE(site.ok()) << site.error().message;
    site_ = std::move(*site);
    auto session = OpenSiteSession(TINY_SITE);
    ASSERT_TRUE(session.ok()) << session.error().message;
    session_ = *session;
    clicks_.keyframe = site_.clicks.keyframe;
    clicks_.cad_points = site_.clicks.cad_points;
    clicks_.pixels = site_.clicks.pixels;
  }
  Site site_;
  std::shared_ptr<const WizardSession> session_;
  RegistrationClicks clicks_;
};

TEST_F(Wizard, SnapsAClickNearACornerToTheModelsVertex) {
  // A ray from 5 m in front of each clicked corner, aimed 3 cm inside the corner on the face.
  const Eigen::Vector3d centre = 0.25 * (clicks_.cad_points[0] + clicks_.cad_points[1] +
                                         clicks_.cad_points[2] + clicks_.cad_points[3]);
  Eigen::Vector3d outward = (clicks_.cad_points[1] - clicks_.cad_points[0])
                                .cross(clicks_.cad_points[3] - clicks_.cad_points[0])
                                .normalized();
  if ((centre + outward - session_->cad.Bounds().center()).norm() <
      (centre - session_->cad.Bounds().center()).norm())
    outward = -outward;
  for (const Eigen::Vector3d& corner : clicks_.cad_points) {
    const Eigen::Vector3d aim = corner + 0.03 * (centre - corner).normalized();
    const Eigen::Vector3d origin = aim + 5 * outward;
    const auto v = SnapToVertex(*session_, origin, (aim - origin).normalized());
    ASSERT_TRUE(v.has_value());
    EXPECT_LT((v->vertex_in_cad - corner).norm(), 1e-6) << corner.transpose();
    EXPECT_EQ(session_->cad.elements[v->element].name, site_.clicks.element);
  }
  EXPECT_FALSE(
      SnapToVertex(*session_, centre + Eigen::Vector3d(0, 0, 1000), Eigen::Vector3d::UnitZ()));
}

TEST_F(Wizard, RegistersTheSiteAndShowsResidualsAndEdges) {
  const ModelMesh mesh = BuildModelMesh(session_->cad);
  auto r = RunWizardRegistration(*session_, clicks_, mesh.edge_positions);
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->report.success) << r->report.message;
  EXPECT_EQ(r->report.method, "refined");
  // Scale and camera centres against the truth, as `plumbline register` is checked.
  std::vector<Rigid3d> truth;
  for (const auto& k : site_.keyframes) truth.push_back(k.cam_from_cad);
  const RegistrationErrors e =
      CompareWithTruth(r->report.cad_from_map, site_.cad_from_map, session_->map, truth);
  EXPECT_LT(e.rotation_error_deg, 0.2);
  EXPECT_LT(e.center_error_m, 0.05);
  EXPECT_LT(e.scale_error_rel, 0.005);
  // The clicked pixels are the as-built corners (1 px noise), the CAD points the design's: the
  // window was built ~18 cm wider, so even the true pose leaves residuals. The registered pose
  // leaves about the same as the true one.
  const std::size_t k = static_cast<std::size_t>(r->keyframe_index);
  double truth_sum_sq = 0;
  for (int i = 0; i < 4; ++i)
    truth_sum_sq +=
        (*site_.camera.Project(site_.keyframes[k].cam_from_cad * clicks_.cad_points[i]) -
         clicks_.pixels[i])
            .squaredNorm();
  const double truth_rms = std::sqrt(truth_sum_sq / 4);
  std::printf("click residual RMS: registered pose %.2f px, true pose %.2f px\n", r->rms_px,
              truth_rms);
  EXPECT_NEAR(r->rms_px, truth_rms, 1.5);
  for (double res : r->residuals_px) EXPECT_TRUE(std::isfinite(res));
  EXPECT_TRUE(r->project.registered);
  EXPECT_FALSE(r->project.planes.empty());
  EXPECT_NE(r->project.registration.report_json.find("uncertainty"), std::string::npos);
  // Edges on the keyframe: many, inside the image (plus the margin).
  ASSERT_GT(r->edges_px.size(), 20u);
  for (const auto& line : r->edges_px)
    for (const Eigen::Vector2d& p : line) {
      EXPECT_GT(p.x(), -0.06 * site_.camera.width);
      EXPECT_LT(p.x(), 1.06 * site_.camera.width);
    }
}

TEST_F(Wizard, MeasurementsAreMeasuredAgainUnderTheNewRegistration) {
  // Registering an open project again keeps its measurements; their distances came from the old
  // poses. A stale width across the clicked window's top edge (the clicks are the as-built
  // corners, 1 px noise) is measured again; one whose keyframe is gone keeps its figures.
  auto r = RunWizardRegistration(*session_, clicks_, {});
  ASSERT_TRUE(r.ok()) << r.error().message;
  ASSERT_TRUE(r->report.success) << r->report.message;
  ProjectData project = r->project;
  ProjectMeasurement width;
  width.id = 1;
  width.keyframe_id = clicks_.keyframe;  // a Keyframe::id, as measurements store it
  width.from_px = clicks_.pixels[0];     // top-left
  width.to_px = clicks_.pixels[1];       // top-right
  width.distance_m = 99;
  width.sigma_m = 1;
  width.method = "plane";
  ProjectMeasurement gone = width;
  gone.id = 2;
  gone.keyframe_id = -12345;
  project.measurements = {width, gone};
  auto failed = RemeasureUnderNewRegistration(project, session_->cad);
  ASSERT_TRUE(failed.ok()) << failed.error().message;
  EXPECT_EQ(*failed, 1);
  auto db = SpatialDatabase::FromData(project, session_->cad);
  ASSERT_TRUE(db.ok()) << db.error().message;
  const Keyframe* keyframe = project.map.FindKeyframe(clicks_.keyframe);
  ASSERT_NE(keyframe, nullptr);
  const Measurement fresh =
      MeasureOnPlane(**db, static_cast<std::size_t>(keyframe - project.map.keyframes.data()),
                     width.from_px, width.to_px);
  ASSERT_TRUE(fresh.ok) << fresh.error;
  EXPECT_DOUBLE_EQ(project.measurements[0].distance_m, fresh.distance_m);
  EXPECT_LT(project.measurements[0].sigma_m, 0.1);
  double built_width = 0;
  for (const auto& w : site_.windows)
    if (w.element == site_.clicks.element) built_width = w.asbuilt_width_m;
  ASSERT_GT(built_width, 0);
  EXPECT_NEAR(project.measurements[0].distance_m, built_width, 0.03);
  EXPECT_EQ(project.measurements[1].distance_m, 99);
}

TEST_F(Wizard, BadClicksAndBadSitesAreMessages) {
  RegistrationClicks same = clicks_;
  for (auto& p : same.pixels) p = clicks_.pixels[0];
  auto r = RunWizardRegistration(*session_, same, {});
  ASSERT_TRUE(r.ok());
  EXPECT_FALSE(r->report.success);
  EXPECT_FALSE(r->report.message.empty());
  RegistrationClicks missing = clicks_;
  missing.keyframe = 123456;
  EXPECT_FALSE(RunWizardRegistration(*session_, missing, {}).ok());
  auto none = OpenSiteSession("/nonexistent/site");
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("/nonexistent/site"), std::string::npos)
      << none.error().message;
}

// The place mode's session and run without a window (wizard_place.hpp): a project whose check
// excluded nothing has nothing to place; the session offers exactly the excluded keyframes, with
// the images folder absolute for PlaceByClicks; clicks in a keyframe that is not excluded are
// PlaceByClicks's refusal, as a result with its message, not an error.
TEST_F(Wizard, ThePlaceModeOffersTheExcludedKeyframesAndRefusesClicksInAKeptOne) {
  const ModelMesh mesh = BuildModelMesh(session_->cad);
  auto r = RunWizardRegistration(*session_, clicks_, mesh.edge_positions);
  ASSERT_TRUE(r.ok() && r->report.success);
  ProjectData project = r->project;
  const std::string source = (std::filesystem::path(TINY_SITE) / "registered.plumbline").string();
  const auto none = SessionForPlacing(project, session_->cad, source);
  ASSERT_FALSE(none.ok());
  EXPECT_NE(none.error().message.find("nothing to place"), std::string::npos)
      << none.error().message;

  ASSERT_EQ(project.keyframe_checks.size(), project.map.keyframes.size());
  project.keyframe_checks[3].state = project.keyframe_checks[7].state = "excluded";
  project.images_dir = "images";  // stored relative to the project, as `plumbline new` stores it
  const auto placing = SessionForPlacing(project, session_->cad, source);
  ASSERT_TRUE(placing.ok()) << placing.error().message;
  const WizardSession& p = **placing;
  EXPECT_EQ(p.kind, WizardKind::kPlace);
  EXPECT_EQ(p.excluded_keyframes, (std::vector<int>{3, 7}));
  EXPECT_TRUE(std::filesystem::path(p.placing.images_dir).is_absolute()) << p.placing.images_dir;
  EXPECT_EQ(p.placing.images_dir, p.images_dir);

  auto refused = RunWizardPlacement(p, clicks_, mesh.edge_positions);
  ASSERT_TRUE(refused.ok()) << refused.error().message;
  EXPECT_TRUE(refused->is_placement);
  EXPECT_FALSE(refused->report.success);
  EXPECT_NE(refused->report.message.find("is not excluded"), std::string::npos)
      << refused->report.message;
}

}  // namespace
}  // namespace plumbline::app
