#include "plumbline/metric/inspect.hpp"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <future>
#include <iomanip>
#include <map>
#include <mutex>
#include <optional>
#include <sstream>
#include <thread>

#include <nlohmann/json.hpp>

#include "plumbline/image/gray_image.hpp"
#include "plumbline/spatial/query.hpp"
#include "plumbline/util/files.hpp"
#include "plumbline/util/parallel.hpp"

namespace plumbline {
namespace {

using Quad = std::array<Eigen::Vector2d, 4>;

const DetectedWindow* Match(const std::vector<DetectedWindow>& detections, const Quad& outline,
                            const InspectOptions& o) {
  return MatchOutline(detections, outline, o.match_centre_fraction, o.match_area_ratio);
}

struct ViewMeasure {
  double width = 0, height = 0, sigma_width = 0, sigma_height = 0;
};

// Top and bottom widths, left and right heights on the plane, as the paper's experiment measures.
std::optional<ViewMeasure> MeasureQuad(const SpatialDatabase& db, std::size_t k, const Quad& c,
                                       const MeasureOptions& mo, std::string* error) {
  const std::array<std::pair<int, int>, 4> edges = {{{0, 1}, {3, 2}, {0, 3}, {1, 2}}};
  std::array<Measurement, 4> m;
  for (int e = 0; e < 4; ++e) {
    m[e] = MeasureOnPlane(db, k, c[edges[e].first], c[edges[e].second], mo);
    if (!m[e].ok) {
      *error = m[e].error;
      return std::nullopt;
    }
  }
  ViewMeasure v;
  v.width = 0.5 * (m[0].distance_m + m[1].distance_m);
  v.height = 0.5 * (m[2].distance_m + m[3].distance_m);
  v.sigma_width = 0.5 * std::hypot(m[0].sigma_m, m[1].sigma_m);
  v.sigma_height = 0.5 * std::hypot(m[2].sigma_m, m[3].sigma_m);
  return v;
}

// Detections per keyframe, each image read once: neighbouring windows share their best views. The
// windows are inspected on several threads: the first to ask for a keyframe decodes it and runs the
// detector, outside the lock; one asking meanwhile waits for that answer. Only the detections are
// kept, never the image, so memory does not grow with the site.
class DetectionCache {
 public:
  DetectionCache(const SpatialDatabase& db, const WindowDetectorOptions& detector)
      : db_(db), detector_(detector) {}
  // The windows detected in keyframe k's image; an error when it cannot be read.
  Result<const std::vector<DetectedWindow>*> Of(std::size_t k) {
    std::shared_future<Result<std::vector<DetectedWindow>>> answer;
    std::promise<Result<std::vector<DetectedWindow>>> mine;
    bool compute = false;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      auto it = detections_.find(k);
      if (it == detections_.end()) {
        it = detections_.emplace(k, mine.get_future().share()).first;
        compute = true;
      }
      answer = it->second;
    }
    if (compute) {
      try {
        auto image = LoadGrayImage(db_.ImagePath(k));
        if (!image)
          mine.set_value(image.error());
        else
          mine.set_value(DetectWindows(*image, detector_));
      } catch (...) {
        mine.set_exception(std::current_exception());  // rethrown to every window asking
      }
    }
    const Result<std::vector<DetectedWindow>>& found = answer.get();
    if (!found) return found.error();
    return &*found;
  }

 private:
  const SpatialDatabase& db_;
  const WindowDetectorOptions& detector_;
  std::mutex mutex_;
  std::map<std::size_t, std::shared_future<Result<std::vector<DetectedWindow>>>> detections_;
};

// The face's corners in keyframe k's image; nullopt when one does not project.
std::optional<Quad> ProjectOutline(const SpatialDatabase& db, std::size_t k,
                                   const ElementFace& face) {
  const Camera& cam = db.CameraOf(k);
  const Rigid3d& cam_from_cad = db.project().keyframe_cam_from_cad[k];
  Quad outline;
  bool projects = true;
  for (int i = 0; i < 4; ++i) {
    const auto p = cam.Project(cam_from_cad * face.corners[i]);
    projects = projects && p.has_value();
    if (p) outline[i] = *p;
  }
  if (!projects) return std::nullopt;
  return outline;
}

// One window's measurements in its best views that show it whole.
struct WindowViews {
  int whole = 0;                 // views tried that show it whole
  std::vector<ViewMeasure> got;  // at most InspectOptions::views
  std::string last_error;        // why the last view tried gave no measurement
};

// Measures the window in `views` (best first), recording the first measured view's keyframe,
// image and corners and every measured keyframe in `w`; an error when an image cannot be read.
Result<WindowViews> MeasureViews(const SpatialDatabase& db, const ElementFace& face,
                                 const std::vector<RankedView>& views,
                                 const std::map<std::int64_t, std::size_t>& index_of,
                                 DetectionCache& detections, const InspectOptions& o,
                                 const MeasureOptions& mo, WindowInspection& w) {
  WindowViews out;
  for (const RankedView& view : views) {
    if (static_cast<int>(out.got.size()) >= o.views) break;
    if (!view.whole) continue;
    ++out.whole;
    const std::size_t k = index_of.at(view.keyframe);
    const Result<const std::vector<DetectedWindow>*> found = detections.Of(k);
    if (!found) return found.error();
    const std::optional<Quad> outline = ProjectOutline(db, k, face);
    if (!outline) continue;
    const DetectedWindow* d = Match(**found, *outline, o);
    if (!d) {
      out.last_error = "no detected window matches it in keyframe " + std::to_string(view.keyframe);
      continue;
    }
    const auto v = MeasureQuad(db, k, d->corners, mo, &out.last_error);
    if (!v) continue;
    if (out.got.empty()) {
      w.keyframe = view.keyframe;
      w.image = view.image;
      w.corners_px = d->corners;
    }
    w.keyframes.push_back(view.keyframe);
    out.got.push_back(*v);
  }
  return out;
}

// The window's measurement, the mean of its views', and its deviation from the design.
void Conclude(const std::vector<ViewMeasure>& got, double tolerance_m, WindowInspection& w) {
  w.measured = true;
  // The views' errors share the registration's, so the mean's sigma is the mean of theirs
  // (conservative), not divided by sqrt(n).
  for (const ViewMeasure& v : got) {
    w.measured_width_m += v.width / got.size();
    w.measured_height_m += v.height / got.size();
    w.sigma_width_m += v.sigma_width / got.size();
    w.sigma_height_m += v.sigma_height / got.size();
  }
  w.deviation_width_m = w.measured_width_m - w.design_width_m;
  w.deviation_height_m = w.measured_height_m - w.design_height_m;
  w.flagged =
      std::abs(w.deviation_width_m) > tolerance_m || std::abs(w.deviation_height_m) > tolerance_m;
}

// One window measured in its ranked views, its design size in w; what throws comes back as an
// Error, so that one window cannot end the inspection.
Result<WindowViews> InspectOne(const SpatialDatabase& db, int element, const QueryOptions& qo,
                               const std::map<std::int64_t, std::size_t>& index_of,
                               DetectionCache& detections, const InspectOptions& o,
                               const MeasureOptions& mo, WindowInspection& w) {
  try {
    const ElementFace face = OutwardFace(db, element);
    w.design_width_m = (face.corners[1] - face.corners[0]).norm();
    w.design_height_m = (face.corners[3] - face.corners[0]).norm();
    return MeasureViews(db, face, RankViews(db, face, qo), index_of, detections, o, mo, w);
  } catch (const std::exception& e) {
    return Error{std::string("threw: ") + e.what()};
  }
}

// Each window on its own, on as many threads as there are cores (each decode of a 4K keyframe and
// its detector run is the long part), into its own slot of `inspected` and of the result; the
// report is then put together in the model's order, as it was on one thread.
std::vector<std::optional<Result<WindowViews>>> InspectEach(
    const SpatialDatabase& db, const std::vector<int>& window_elements, const QueryOptions& qo,
    const std::map<std::int64_t, std::size_t>& index_of, const InspectOptions& o,
    const MeasureOptions& mo, std::vector<WindowInspection>& inspected) {
  const CadModel& cad = db.cad();
  DetectionCache detections(db, o.detector);
  inspected.assign(window_elements.size(), {});
  std::vector<std::optional<Result<WindowViews>>> outcome(window_elements.size());
  std::atomic<std::size_t> next{0};
  std::mutex progress_mutex;
  int done = 0;
  const auto work = [&] {
    for (std::size_t i; (i = next++) < window_elements.size();) {
      const int e = window_elements[i];
      WindowInspection& w = inspected[i];
      w.element = cad.elements[e].name;
      w.guid = cad.elements[e].guid;
      outcome[i] = InspectOne(db, e, qo, index_of, detections, o, mo, w);
      std::lock_guard<std::mutex> lock(progress_mutex);
      if (o.progress) o.progress(++done, static_cast<int>(window_elements.size()));
    }
  };
  const unsigned threads = static_cast<unsigned>(
      std::clamp<std::size_t>(static_cast<std::size_t>(ThreadCount(o.threads)), 1,
                              std::min<std::size_t>(8, window_elements.size())));
  std::vector<std::thread> pool;
  for (unsigned t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return outcome;
}

}  // namespace

InspectionReport InspectWindows(const SpatialDatabase& db, const InspectOptions& o) {
  InspectionReport r;
  r.tolerance_m = o.tolerance_m;
  if (Status s = o.Check(); !s) {
    r.error = s.error().message;
    return r;
  }
  const CadModel& cad = db.cad();
  const auto& keyframes = db.project().map.keyframes;
  std::map<std::int64_t, std::size_t> index_of;
  for (std::size_t i = 0; i < keyframes.size(); ++i) index_of[keyframes[i].id] = i;
  std::vector<int> window_elements;
  for (std::size_t e = 0; e < cad.elements.size(); ++e)
    if (cad.elements[e].type == "IfcWindow") window_elements.push_back(static_cast<int>(e));
  if (window_elements.empty()) {
    r.error = "the model has no IfcWindow element to inspect";
    return r;
  }
  QueryOptions qo;
  qo.top_k = o.max_views_tried;
  MeasureOptions mo;
  mo.click_sigma_px = o.corner_sigma_px;
  std::vector<WindowInspection> inspected;
  const std::vector<std::optional<Result<WindowViews>>> outcome =
      InspectEach(db, window_elements, qo, index_of, o, mo, inspected);

  int failed = 0;
  std::string first_failure;
  for (std::size_t i = 0; i < window_elements.size(); ++i) {
    WindowInspection& w = inspected[i];
    const Result<WindowViews>& views = *outcome[i];
    if (!views) {
      // This window only: the others are still measured.
      WindowInspection refused;
      refused.element = w.element, refused.guid = w.guid;
      refused.design_width_m = w.design_width_m, refused.design_height_m = w.design_height_m;
      refused.reason = "failed: " + views.error().message;
      w = std::move(refused);
      if (failed++ == 0) first_failure = w.element + ": " + w.reason;
    } else if (views->got.empty()) {
      w.views_whole = views->whole;
      w.reason = views->whole == 0 ? "no keyframe sees it whole" : views->last_error;
    } else {
      w.views_whole = views->whole;
      Conclude(views->got, o.tolerance_m, w);
      ++r.measured;
      r.flagged += w.flagged;
      r.mean_deviation_width_m += w.deviation_width_m;
      r.mean_deviation_height_m += w.deviation_height_m;
    }
    r.windows.push_back(std::move(w));
  }
  if (failed > 0 && r.measured == 0) {  // nothing at all inspected: the images folder is wrong
    r.error = "no window could be inspected (" + std::to_string(failed) + " failed), e.g. " +
              first_failure;
    return r;
  }
  if (r.measured) {
    r.mean_deviation_width_m /= r.measured;
    r.mean_deviation_height_m /= r.measured;
  }
  r.ok = true;
  return r;
}

InspectionCheck CheckInspection(const InspectionReport& r,
                                const std::vector<InspectionTruth>& truth) {
  InspectionCheck c;
  std::map<std::string, const InspectionTruth*> by_element;
  for (const InspectionTruth& t : truth) by_element[t.element] = &t;
  double sum_w = 0, sum_h = 0;
  for (const WindowInspection& w : r.windows) {
    const auto it = by_element.find(w.element);
    if (it == by_element.end()) continue;
    const InspectionTruth& t = *it->second;
    if (t.seen_whole) {
      ++c.seen_whole;
      if (w.measured)
        ++c.seen_whole_measured;
      else
        c.missed.push_back(w.element);
    }
    if (!w.measured) continue;
    ++c.measured;
    const double ew = w.measured_width_m - t.asbuilt_width_m,
                 eh = w.measured_height_m - t.asbuilt_height_m;
    c.max_abs_width_error_m = std::max(c.max_abs_width_error_m, std::abs(ew));
    c.max_abs_height_error_m = std::max(c.max_abs_height_error_m, std::abs(eh));
    sum_w += ew * ew, sum_h += eh * eh;
    const bool deviates = std::abs(t.asbuilt_width_m - w.design_width_m) > r.tolerance_m ||
                          std::abs(t.asbuilt_height_m - w.design_height_m) > r.tolerance_m;
    c.truly_deviating += deviates;
    if (deviates == w.flagged)
      ++c.correct_flags;
    else if (w.flagged)
      ++c.false_flags;
    else
      ++c.missed_flags;
  }
  if (c.measured) {
    c.rms_width_error_m = std::sqrt(sum_w / c.measured);
    c.rms_height_error_m = std::sqrt(sum_h / c.measured);
  }
  return c;
}

Status WriteInspection(const InspectionReport& r, const std::filesystem::path& dir) {
  nlohmann::json windows = nlohmann::json::array();
  std::ostringstream csv;
  csv << "element,guid,measured,keyframe,design_width_m,design_height_m,measured_width_m,measured_"
         "height_m,"
         "sigma_width_m,sigma_height_m,deviation_width_m,deviation_height_m,flagged,reason\n";
  csv << std::fixed << std::setprecision(4);
  for (const WindowInspection& w : r.windows) {
    nlohmann::json j = {{"element", w.element},
                        {"guid", w.guid},
                        {"measured", w.measured},
                        {"design_width_m", w.design_width_m},
                        {"design_height_m", w.design_height_m},
                        {"flagged", w.flagged}};
    if (w.measured) {
      j["keyframe"] = w.keyframe;
      j["image"] = w.image;
      j["keyframes"] = w.keyframes;
      j["measured_width_m"] = w.measured_width_m;
      j["measured_height_m"] = w.measured_height_m;
      j["sigma_width_m"] = w.sigma_width_m;
      j["sigma_height_m"] = w.sigma_height_m;
      j["deviation_width_m"] = w.deviation_width_m;
      j["deviation_height_m"] = w.deviation_height_m;
      nlohmann::json corners = nlohmann::json::array();
      for (const auto& c : w.corners_px) corners.push_back({c.x(), c.y()});
      j["corners_px"] = corners;
    } else {
      // Not measured is not zero: the values are null and the reason says why.
      for (const char* key : {"keyframe", "measured_width_m", "measured_height_m",
                              "deviation_width_m", "deviation_height_m"})
        j[key] = nullptr;
      j["reason"] = w.reason;
    }
    windows.push_back(j);
    // The reason is free text: quoted, with quotes doubled (RFC 4180).
    std::string reason;
    for (char ch : w.reason) reason += ch == '"' ? std::string("\"\"") : std::string(1, ch);
    csv << w.element << ',' << w.guid << ',' << (w.measured ? "yes" : "no") << ',';
    if (w.measured)
      csv << w.keyframe << ',' << w.design_width_m << ',' << w.design_height_m << ','
          << w.measured_width_m << ',' << w.measured_height_m << ',' << w.sigma_width_m << ','
          << w.sigma_height_m << ',' << w.deviation_width_m << ',' << w.deviation_height_m << ',';
    else
      csv << ',' << w.design_width_m << ',' << w.design_height_m << ",,,,,,,";
    csv << (w.flagged ? "yes" : "no") << ",\"" << reason << "\"\n";
  }
  const nlohmann::json doc = {{"windows", windows},
                              {"tolerance_m", r.tolerance_m},
                              {"summary",
                               {{"windows", r.windows.size()},
                                {"measured", r.measured},
                                {"not_measured", r.windows.size() - r.measured},
                                {"flagged", r.flagged},
                                {"mean_deviation_width_m", r.mean_deviation_width_m},
                                {"mean_deviation_height_m", r.mean_deviation_height_m}}}};
  std::error_code ec;
  std::filesystem::create_directories(dir, ec);
  if (ec) return Error{dir.string() + ": cannot create the folder: " + ec.message()};
  if (auto s = WriteFileAtomic(dir / "inspection.json", doc.dump(2) + "\n"); !s.ok()) return s;
  return WriteFileAtomic(dir / "inspection.csv", csv.str());
}

}  // namespace plumbline
