#include "atlas.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

#include <opencv2/imgproc.hpp>

namespace plumbline::texture_detail {

Result<TexturedModel> PackAtlas(const std::vector<TexturePlane>& planes,
                                const std::vector<PlaneTexture>& textures,
                                const TextureOptions& options) {
  PLUMBLINE_CHECK(planes.size() == textures.size());
  const int pad = std::max(0, options.atlas_padding_px);
  const int half = pad / 2;
  std::vector<int> order(planes.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return textures[a].bgr.rows > textures[b].bgr.rows; });
  double area = 0;
  int widest = 0;
  for (const auto& t : textures) {
    area += static_cast<double>(t.bgr.cols + pad) * (t.bgr.rows + pad);
    widest = std::max(widest, t.bgr.cols + pad);
  }
  // Roughly square, never narrower than the widest chart.
  const int atlas_width =
      (std::max(widest, static_cast<int>(std::ceil(std::sqrt(area * 1.1)))) + 3) / 4 * 4;
  std::vector<cv::Point> slot(planes.size());
  int x = 0, y = 0, shelf = 0;
  for (int i : order) {
    const int w = textures[i].bgr.cols + pad, h = textures[i].bgr.rows + pad;
    if (x + w > atlas_width) {
      y += shelf;
      x = 0;
      shelf = 0;
    }
    slot[i] = cv::Point(x, y);
    x += w;
    shelf = std::max(shelf, h);
  }
  const int atlas_height = (y + shelf + 3) / 4 * 4;
  if (atlas_width > options.max_atlas_px || atlas_height > options.max_atlas_px)
    return Error{"the texture atlas would be " + std::to_string(atlas_width) + "x" +
                 std::to_string(atlas_height) + " texels, over the limit of " +
                 std::to_string(options.max_atlas_px) +
                 ": choose a coarser texel size or a smaller region"};

  cv::Mat atlas(atlas_height, atlas_width, CV_8UC3, cv::Scalar::all(128));
  cv::Mat mask(atlas_height, atlas_width, CV_8U, cv::Scalar(0));
  TexturedModel model;
  model.texel_size_m = options.texel_size_m;
  model.atlas_width = atlas_width;
  model.atlas_height = atlas_height;
  for (size_t i = 0; i < planes.size(); ++i) {
    const PlaneTexture& t = textures[i];
    cv::Mat framed;
    cv::copyMakeBorder(t.bgr, framed, half, pad - half, half, pad - half, cv::BORDER_REPLICATE);
    framed.copyTo(atlas(cv::Rect(slot[i].x, slot[i].y, framed.cols, framed.rows)));
    t.mask.copyTo(mask(cv::Rect(slot[i].x + half, slot[i].y + half, t.mask.cols, t.mask.rows)));
    TexturedPlane tp;
    tp.plane = planes[i];
    tp.atlas_x = slot[i].x + half;
    tp.atlas_y = slot[i].y + half;
    tp.width_px = t.bgr.cols;
    tp.height_px = t.bgr.rows;
    // The quad ends at the rectangle, inside its last texel.
    const double u0 = tp.atlas_x, v0 = tp.atlas_y;
    const double u1 = u0 + planes[i].width_m / options.texel_size_m;
    const double v1 = v0 + planes[i].height_m / options.texel_size_m;
    tp.uv = {Eigen::Vector2d(u0 / atlas_width, v0 / atlas_height),
             Eigen::Vector2d(u1 / atlas_width, v0 / atlas_height),
             Eigen::Vector2d(u1 / atlas_width, v1 / atlas_height),
             Eigen::Vector2d(u0 / atlas_width, v1 / atlas_height)};
    model.planes.push_back(tp);
  }
  cv::Mat rgb;
  cv::cvtColor(atlas, rgb, cv::COLOR_BGR2RGB);
  model.atlas_rgb.assign(rgb.data, rgb.data + rgb.total() * 3);
  model.atlas_mask.assign(mask.data, mask.data + mask.total());
  return model;
}

}  // namespace plumbline::texture_detail
