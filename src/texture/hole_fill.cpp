#include <opencv2/imgproc.hpp>

#include "plane_texture.hpp"

namespace plumbline::texture_detail {
namespace {

// Premultiplied colour and weight; returns colour/weight with holes filled from coarser levels.
cv::Mat PushPull(const cv::Mat& colour_w, const cv::Mat& weight) {
  if (colour_w.cols <= 2 || colour_w.rows <= 2) {
    cv::Mat out;
    const cv::Scalar sum_c = cv::sum(colour_w);
    const double sum_w = cv::sum(weight)[0];
    out.create(colour_w.size(), CV_32FC3);
    out.setTo(sum_w > 0 ? sum_c / sum_w : cv::Scalar::all(128));
    return out;
  }
  cv::Mat small_c, small_w;
  cv::pyrDown(colour_w, small_c);
  cv::pyrDown(weight, small_w);
  cv::Mat coarse = PushPull(small_c, small_w);
  cv::Mat up;
  cv::resize(coarse, up, colour_w.size(), 0, 0, cv::INTER_LINEAR);
  cv::Mat out(colour_w.size(), CV_32FC3);
  for (int y = 0; y < out.rows; ++y)
    for (int x = 0; x < out.cols; ++x) {
      const float w = weight.at<float>(y, x);
      // Pixels with little weight lean on the coarser level.
      const cv::Vec3f c = colour_w.at<cv::Vec3f>(y, x);
      const cv::Vec3f u = up.at<cv::Vec3f>(y, x);
      out.at<cv::Vec3f>(y, x) =
          w >= 1e-3f ? cv::Vec3f(c / w) * std::min(1.f, w) + u * (1 - std::min(1.f, w)) : u;
    }
  return out;
}

}  // namespace

cv::Mat FillHoles(const cv::Mat& bgr, const cv::Mat& mask) {
  cv::Mat weight, colour;
  mask.convertTo(weight, CV_32F, 1.0 / 255);
  bgr.convertTo(colour, CV_32FC3);
  cv::Mat weight3;
  cv::merge(std::vector<cv::Mat>{weight, weight, weight}, weight3);
  cv::Mat colour_w = colour.mul(weight3);
  cv::Mat filled = PushPull(colour_w, weight);
  cv::Mat out;
  filled.convertTo(out, CV_8UC3);
  bgr.copyTo(out, mask);  // valid pixels stay exact
  return out;
}

}  // namespace plumbline::texture_detail
