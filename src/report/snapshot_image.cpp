#include "plumbline/report/snapshot_image.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace plumbline {
namespace {

// For every snapshot pixel, where it samples the photo (outside the photo's part: -1, black).
void SnapshotMaps(const Camera& camera, const SnapshotView& view, cv::Mat& map_x, cv::Mat& map_y) {
  map_x.create(view.height, view.width, CV_32FC1);
  map_y.create(view.height, view.width, CV_32FC1);
  const Eigen::Vector2d c = view.Centre();
  for (int v = 0; v < view.height; ++v)
    for (int u = 0; u < view.width; ++u) {
      float x = -1, y = -1;
      if (v >= view.photo_y0 && v < view.photo_y1 && u >= view.photo_x0 && u < view.photo_x1) {
        const Eigen::Vector3d ray((u - c.x()) / view.focal_px, (v - c.y()) / view.focal_px, 1);
        if (const auto pixel = camera.Project(ray)) {
          x = static_cast<float>(pixel->x());
          y = static_cast<float>(pixel->y());
        }
      }
      map_x.at<float>(v, u) = x;
      map_y.at<float>(v, u) = y;
    }
}

std::vector<std::uint8_t> Png(const cv::Mat& image) {
  std::vector<std::uint8_t> bytes;
  cv::imencode(".png", image, bytes);
  return bytes;
}

cv::Mat Crop(const cv::Mat& image, const SnapshotOutline& outline, int max_side) {
  Eigen::AlignedBox2d box;
  for (const Eigen::Vector2d& p : outline.points_px) box.extend(p);
  const Eigen::Vector2d size = box.sizes();
  const double grow = 0.25 * size.maxCoeff() + 8;
  cv::Rect r(cv::Point(static_cast<int>(std::floor(box.min().x() - grow)),
                       static_cast<int>(std::floor(box.min().y() - grow))),
             cv::Point(static_cast<int>(std::ceil(box.max().x() + grow)),
                       static_cast<int>(std::ceil(box.max().y() + grow))));
  r &= cv::Rect(0, 0, image.cols, image.rows);
  if (r.area() <= 0) return image;
  cv::Mat crop = image(r).clone();
  const double scale = std::min(1.0, max_side / static_cast<double>(std::max(r.width, r.height)));
  if (scale < 1) cv::resize(crop, crop, cv::Size(), scale, scale, cv::INTER_AREA);
  return crop;
}

}  // namespace

Result<SnapshotPngs> RenderSnapshot(const std::filesystem::path& photo, const Camera& camera,
                                    const SnapshotView& view,
                                    const std::vector<SnapshotOutline>& outlines,
                                    int crop_max_side_px) {
  const cv::Mat image = cv::imread(photo.string(), cv::IMREAD_COLOR);
  if (image.empty()) return Error{"cannot read keyframe image " + photo.string()};
  if (image.cols != camera.width || image.rows != camera.height)
    return Error{"keyframe image " + photo.string() + " is " + std::to_string(image.cols) + "x" +
                 std::to_string(image.rows) + ", its camera " + std::to_string(camera.width) + "x" +
                 std::to_string(camera.height)};
  cv::Mat map_x, map_y, snapshot;
  SnapshotMaps(camera, view, map_x, map_y);
  cv::remap(image, snapshot, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar());
  for (const SnapshotOutline& o : outlines) {
    std::vector<cv::Point> polygon;
    constexpr int kShift = 4;  // sub-pixel vertices
    for (const Eigen::Vector2d& p : o.points_px)
      polygon.emplace_back(static_cast<int>(std::lround(p.x() * (1 << kShift))),
                           static_cast<int>(std::lround(p.y() * (1 << kShift))));
    cv::polylines(snapshot, polygon, true, cv::Scalar(o.rgb[2], o.rgb[1], o.rgb[0]), o.thickness_px,
                  cv::LINE_AA, kShift);
  }
  SnapshotPngs out;
  out.snapshot = Png(snapshot);
  if (!outlines.empty()) out.crop = Png(Crop(snapshot, outlines.front(), crop_max_side_px));
  if (out.snapshot.empty()) return Error{"cannot encode the snapshot of " + photo.string()};
  return out;
}

std::pair<int, int> PngSize(const std::vector<std::uint8_t>& png) {
  static const std::uint8_t kSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};
  if (png.size() < 24 || !std::equal(kSignature, kSignature + 8, png.begin())) return {0, 0};
  auto be32 = [&png](int at) {
    return png[at] << 24 | png[at + 1] << 16 | png[at + 2] << 8 | png[at + 3];
  };
  return {be32(16), be32(20)};
}

}  // namespace plumbline
