#include "plumbline/metric/paper_measure.hpp"

#include <cmath>

#include "plumbline/spatial/query.hpp"

namespace plumbline {

Measurement MeasurePaper(const SpatialDatabase& db, std::size_t k, const GrayImage& image,
                         const Eigen::Vector2d& from_px, const Eigen::Vector2d& to_px,
                         const MeasureOptions& o, const WindowDetectorOptions& detector) {
  Measurement m;
  m.method = "paper";
  for (const Status& s : {o.Check(), detector.Check()}) {
    if (s) continue;
    m.error = s.error().message;
    return m;
  }
  if (k >= db.project().map.keyframes.size()) {
    m.error = "keyframe index " + std::to_string(k) + " is out of range";
    return m;
  }
  const Camera& cam = db.CameraOf(k);
  for (const auto& [name, px] : {std::pair{"--from", from_px}, std::pair{"--to", to_px}})
    if (!px.allFinite() || !cam.IsInside(px)) {
      m.error = std::string(name) + " is outside the keyframe";
      return m;
    }
  const std::vector<DetectedWindow> windows = DetectWindows(image, detector);
  if (windows.empty()) {
    m.error = "no window detected in keyframe " + std::to_string(db.project().map.keyframes[k].id) +
              ": the paper's method takes its scale from one";
    return m;
  }
  const Eigen::Vector2d mid = 0.5 * (from_px + to_px);
  const DetectedWindow* nearest = nullptr;
  double best = 1e300;
  for (const DetectedWindow& w : windows) {
    const Eigen::Vector2d c = 0.25 * (w.corners[0] + w.corners[1] + w.corners[2] + w.corners[3]);
    if ((c - mid).norm() < best) best = (c - mid).norm(), nearest = &w;
  }
  // Its CAD height: the window element the ray through the detected quad's centre hits.
  const Eigen::Vector2d centre = 0.25 * (nearest->corners[0] + nearest->corners[1] +
                                         nearest->corners[2] + nearest->corners[3]);
  const auto& g = db.Geometry(k);
  const auto hit = db.scene().FirstHit(g.centre, g.R.transpose() * cam.RayFromPixel(centre));
  if (!hit || db.cad().elements[hit->element].type != "IfcWindow") {
    m.error = "the window detected nearest the clicks is not a window of the model";
    return m;
  }
  const ElementFace face = OutwardFace(db, hit->element);
  const double cad_height = (face.corners[0] - face.corners[3]).norm();
  if (!(nearest->height_px > 1)) {
    m.error = "the detected window has no height in pixels";
    return m;
  }
  const double scale = cad_height / nearest->height_px;  // metres per pixel
  m.element = db.cad().elements[hit->element].name;
  m.plane_source = "scale from the nearest detected window";
  m.distance_m = (to_px - from_px).norm() * scale;
  // One sigma: both clicks (sqrt 2 along the line) and a half-pixel corner error on the detected
  // height, which scales the whole distance. The method's own bias (perspective, lens
  // distortion, windows built unlike their design) is not in it — that is its weakness.
  const double rel_scale = 0.5 / nearest->height_px;
  m.sigma_m =
      std::sqrt(2 * std::pow(scale * o.click_sigma_px, 2) + std::pow(m.distance_m * rel_scale, 2));
  m.ok = true;
  return m;
}

}  // namespace plumbline
