// The stitcher-mosaic plausibility check (issue 15 item 7) on constructed transforms, and its
// reading of cv::Stitcher's SCANS transforms checked against OpenCV's own AffineWarper.
#include "../../src/texture/mosaic_check.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <opencv2/stitching/detail/warpers.hpp>

namespace plumbline::texture_detail {
namespace {

// A similarity as the stitcher's partial-affine bundle adjuster gives: scale s, rotation by
// angle_deg, translation t (registration-resolution pixels).
Eigen::Matrix3d Similarity(double s, double angle_deg, double tx, double ty) {
  const double a = angle_deg * M_PI / 180;
  Eigen::Matrix3d m = Eigen::Matrix3d::Identity();
  m << s * std::cos(a), -s * std::sin(a), tx, s * std::sin(a), s * std::cos(a), ty, 0, 0, 1;
  return m;
}

// Three 1920x1080 keyframes registered at 0.6 Mpx (scale 0.538: 1033 x 581) side by side, 400
// work pixels apart, composed at full size: about 1833 x 581 work pixels, 3407 x 1080 composed.
constexpr double kWork = 0.53791, kComposeFromWork = 1 / kWork;
std::vector<StitchedImage> ThreeAlongTheFacade() {
  std::vector<StitchedImage> images(3);
  for (int i = 0; i < 3; ++i) {
    images[i].affine = Similarity(1, 0, -400.0 * i, 0);  // L^T (p - t): image i lies 400 i right
    images[i].size_px = kWork * Eigen::Vector2d(1920, 1080);
  }
  return images;
}

TEST(MosaicCheck, ExtentIsTheUnionOfTheWarpedImages) {
  const Eigen::Vector2d e = StitcherMosaicExtent(ThreeAlongTheFacade(), kComposeFromWork);
  EXPECT_NEAR(e.x(), 1920 + 800 / kWork, 1e-6);  // 3407 px
  EXPECT_NEAR(e.y(), 1080, 1e-6);
}

TEST(MosaicCheck, ExtentAgreesWithOpenCvsAffineWarper) {
  // cv::Stitcher (SCANS) composes each image at the rectangle AffineWarper::warpRoi gives for its
  // camera (K = identity at the registration resolution) and the panorama is their union.
  std::vector<StitchedImage> images = ThreeAlongTheFacade();
  images[1].affine = Similarity(0.93, 12, -380, 25);
  images[2].affine = Similarity(1.08, -7, -820, -40);
  cv::Point lo(INT_MAX, INT_MAX), hi(INT_MIN, INT_MIN);
  for (const StitchedImage& image : images) {
    cv::Mat_<float> R(3, 3), K = cv::Mat_<float>::eye(3, 3);
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) R(r, c) = static_cast<float>(image.affine(r, c));
    cv::detail::AffineWarper warper(1.0f);
    const cv::Size size(static_cast<int>(std::lround(image.size_px.x())),
                        static_cast<int>(std::lround(image.size_px.y())));
    const cv::Rect roi = warper.warpRoi(size, K, R);
    lo = cv::Point(std::min(lo.x, roi.x), std::min(lo.y, roi.y));
    hi = cv::Point(std::max(hi.x, roi.br().x), std::max(hi.y, roi.br().y));
  }
  const Eigen::Vector2d e = StitcherMosaicExtent(images, 1.0);
  EXPECT_NEAR(e.x(), hi.x - lo.x, 2.0);  // warpRoi rounds each rectangle to whole pixels
  EXPECT_NEAR(e.y(), hi.y - lo.y, 2.0);
}

TEST(MosaicCheck, PlausibleTransformsPass) {
  // The poses predict 3300 x 1150 px (the keyframes' scales differ a little from the first's).
  EXPECT_EQ(CheckMosaicTransforms(ThreeAlongTheFacade(), kComposeFromWork, {3300, 1150}),
            std::nullopt);
}

TEST(MosaicCheck, BlownUpScaleIsRefusedWithBothExtents) {
  std::vector<StitchedImage> images = ThreeAlongTheFacade();
  images[2].affine = Similarity(5, 0, -400.0 * 2, 0);  // one image 5x too large
  const auto why = CheckMosaicTransforms(images, kComposeFromWork, {3300, 1150});
  ASSERT_TRUE(why.has_value());
  // Image 3 spans 5 (p + (800, 0)): x to 5 (800 + 1033) work px, 4000 / 0.538 + 9600 = 17036
  // composed; y to 5 x 1080 = 5400.
  EXPECT_EQ(*why,
            "the stitcher's transforms make the mosaic 17036 x 5400 px, the registered poses "
            "3300 x 1150 px: widths differ more than 4x");
}

TEST(MosaicCheck, MosaicBeyondOpenCvsLimitIsRefusedEvenWhenThePosesAgree) {
  std::vector<StitchedImage> images = ThreeAlongTheFacade();
  for (auto& image : images) image.affine.topLeftCorner<2, 2>() *= 12;
  const Eigen::Vector2d e = StitcherMosaicExtent(images, kComposeFromWork);
  ASSERT_GT(e.x(), 32767);
  const auto why = CheckMosaicTransforms(images, kComposeFromWork, e);
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("beyond OpenCV's limit of 32766 px a side"), std::string::npos) << *why;
}

TEST(MosaicCheck, DegenerateAffineIsRefused) {
  std::vector<StitchedImage> images = ThreeAlongTheFacade();
  images[1].affine.topLeftCorner<2, 2>() << 1, 1, 1, 1;  // squashes the image onto a line
  auto why = CheckMosaicTransforms(images, kComposeFromWork, {3300, 1150});
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("the stitcher's transform of image 2 is degenerate (singular values 2 and"),
            std::string::npos)
      << *why;
  images[1].affine(0, 2) = NAN;
  why = CheckMosaicTransforms(images, kComposeFromWork, {3300, 1150});
  ASSERT_TRUE(why.has_value());
  EXPECT_EQ(*why, "the stitcher's transform of image 2 is not finite");
}

TEST(MosaicCheck, CollapsedMosaicIsRefused) {
  // All images shrunk to a tenth: the mosaic is far smaller than the poses say.
  std::vector<StitchedImage> images = ThreeAlongTheFacade();
  for (auto& image : images) image.affine.topLeftCorner<2, 2>() *= 0.1;
  const auto why = CheckMosaicTransforms(images, kComposeFromWork, {3300, 1150});
  ASSERT_TRUE(why.has_value());
  EXPECT_NE(why->find("widths differ more than 4x"), std::string::npos) << *why;
}

TEST(MosaicCheck, PanoramaSize) {
  EXPECT_EQ(CheckPanoramaSize(32766, 2000), std::nullopt);
  const auto why = CheckPanoramaSize(40210, 2000);
  ASSERT_TRUE(why.has_value());
  EXPECT_EQ(*why,
            "cv::Stitcher's panorama is 40210 x 2000 px, beyond OpenCV's limit of 32766 px a "
            "side");
}

}  // namespace
}  // namespace plumbline::texture_detail
