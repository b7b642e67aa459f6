// TextureRegion: the region's planes, one texture each by the chosen method, one atlas.
#include "plumbline/texture/texture.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "atlas.hpp"
#include "plane_texture.hpp"
#include "plumbline/util/parallel.hpp"
#include "view_alignment.hpp"
#include "window_openings.hpp"

namespace plumbline {

using texture_detail::KeyframeImageCache;
using texture_detail::PlaneTexture;

const char* TextureMethodName(TextureMethod method) {
  return method == TextureMethod::kPaper ? "paper" : "ortho";
}

bool ParseTextureMethod(const std::string& name, TextureMethod* method) {
  if (name == "ortho")
    *method = TextureMethod::kOrtho;
  else if (name == "paper")
    *method = TextureMethod::kPaper;
  else
    return false;
  return true;
}

double TextureReport::Coverage() const {
  std::int64_t seen = 0, textured = 0;
  for (const auto& p : planes) {
    seen += p.seen_texels;
    textured += std::min(p.textured_texels, p.seen_texels);
  }
  return seen > 0 ? static_cast<double>(textured) / seen : 1.0;
}

namespace {

using Clock = std::chrono::steady_clock;

void Progress(const TextureOptions& options, const char* stage, int done, int total) {
  if (options.progress) options.progress(stage, done, total);
}

// True when the caller asked to stop; the report then carries the message TextureRegion returns.
bool Cancelled(const TextureOptions& options, TextureReport& r) {
  if (!options.cancelled || !options.cancelled()) return false;
  r.message = texture_detail::kCancelledMessage;
  return true;
}

// One plane's texture by the chosen method (the paper's with its seen texels counted); what it
// throws (cv::Exception is a std::exception) comes back as an Error, so that one plane cannot end
// the run.
Result<PlaneTexture> TextureOnePlane(const SpatialDatabase& db, const TexturePlane& plane,
                                     const TextureOptions& options, KeyframeImageCache& images,
                                     const texture_detail::ViewCorrections* corrected) {
  try {
    if (options.method == TextureMethod::kOrtho)
      return texture_detail::OrthoTexture(db, plane, options, images, corrected);
    auto texture = texture_detail::PaperTexture(db, plane, options, images);
    if (texture)
      texture_detail::CountSeenTexels(db, plane, options, texture->mask, 4,
                                      &texture->report.seen_texels,
                                      &texture->report.textured_texels);
    return texture;
  } catch (const std::exception& e) {
    return Error{std::string("threw: ") + e.what()};
  }
}

// A plane whose texturing failed: grey, nothing textured, ok = false with the plane and why.
PlaneTexture RefusedPlane(const SpatialDatabase& db, const TexturePlane& plane,
                          const TextureOptions& options, const std::string& why) {
  PlaneTexture t;
  PlaneTextureReport& report = t.report;
  report.plane = plane.plane;
  report.name = plane.ChartName();
  report.width_px = texture_detail::TexelsAlong(plane.width_m, options.texel_size_m);
  report.height_px = texture_detail::TexelsAlong(plane.height_m, options.texel_size_m);
  report.texels = static_cast<std::int64_t>(report.width_px) * report.height_px;
  report.candidate_views = static_cast<int>(plane.keyframes.size());
  report.ok = false;
  report.message = report.name + " refused: " + why;
  t.bgr = cv::Mat(report.height_px, report.width_px, CV_8UC3, cv::Scalar::all(128));
  t.mask = cv::Mat(report.height_px, report.width_px, CV_8U, cv::Scalar(0));
  try {  // its seen texels count against the coverage
    texture_detail::CountSeenTexels(db, plane, options, t.mask, 4, &report.seen_texels,
                                    &report.textured_texels);
  } catch (const std::exception&) {
    report.seen_texels = report.textured_texels = 0;
  }
  return t;
}

// Charts of at most this many texels (column and slab sides, reveals, narrow planes) are textured
// side by side, one thread each: inside one, each stage's parallel loop has too few rows or views
// to keep every core busy (on the paper site 145 of its 147 charts, 1.8 s of the 6.4 s). Larger
// ones are textured one at a time on every thread.
constexpr std::int64_t kSideBySideTexels = 250'000;
// Charts textured side by side between two polls of progress and cancellation.
constexpr size_t kSideBySideBatch = 16;

std::int64_t TexelsOf(const TexturePlane& plane, const TextureOptions& options) {
  return static_cast<std::int64_t>(
             texture_detail::TexelsAlong(plane.width_m, options.texel_size_m)) *
         texture_detail::TexelsAlong(plane.height_m, options.texel_size_m);
}

// The options a chart textured side by side with others gets: one thread, no callbacks (the
// callbacks are the calling thread's).
TextureOptions OneThread(const TextureOptions& options) {
  TextureOptions one = options;
  one.threads = 1;
  one.progress = nullptr;
  one.cancelled = nullptr;
  return one;
}

// fn(i, options) for every i in [first, last): side by side, one thread each, when side_by_side;
// else in turn with the options as they are.
template <class Fn>
void ForCharts(size_t first, size_t last, bool side_by_side, const TextureOptions& options,
               Fn&& fn) {
  if (!side_by_side) {
    for (size_t i = first; i < last; ++i) fn(i, options);
    return;
  }
  const TextureOptions one = OneThread(options);
  ParallelFor(static_cast<int>(last - first), options.threads,
              [&](int k) { fn(first + static_cast<size_t>(k), one); });
}

// One texture per plane by the chosen method, timed, its report appended to r.planes in the
// planes' order. A plane whose texturing fails is refused (RefusedPlane) and the others still
// textured; errors: cancelled, or every plane refused (nothing at all textured).
Status TextureEachPlane(const SpatialDatabase& db, const std::vector<TexturePlane>& planes,
                        const TextureOptions& options, KeyframeImageCache& images,
                        const texture_detail::ViewCorrections* corrected, TextureReport& r,
                        std::vector<PlaneTexture>* textures) {
  const char* stage = options.method == TextureMethod::kOrtho ? "ortho" : "stitch";
  size_t refused = 0;
  std::string first_refusal;
  for (size_t first = 0, last; first < planes.size(); first = last) {
    Progress(options, stage, static_cast<int>(first), static_cast<int>(planes.size()));
    if (Cancelled(options, r)) return Error{r.message};
    // A batch of small charts, or one large one.
    const bool small = TexelsOf(planes[first], options) <= kSideBySideTexels;
    for (last = first + 1; small && last < planes.size() && last - first < kSideBySideBatch &&
                           TexelsOf(planes[last], options) <= kSideBySideTexels;
         ++last) {
    }
    std::vector<std::optional<Result<PlaneTexture>>> done(last - first);
    std::vector<double> seconds(last - first);
    ForCharts(first, last, small, options, [&](size_t p, const TextureOptions& o) {
      const auto plane_start = Clock::now();
      done[p - first] = TextureOnePlane(db, planes[p], o, images, corrected);
      seconds[p - first] = std::chrono::duration<double>(Clock::now() - plane_start).count();
    });
    for (size_t p = first; p < last; ++p) {
      Result<PlaneTexture>& texture = *done[p - first];
      if (!texture && texture.error().message == texture_detail::kCancelledMessage) {
        r.message = texture.error().message;
        return texture.error();
      }
      if (!texture) {
        texture = RefusedPlane(db, planes[p], options, texture.error().message);
        if (refused++ == 0) first_refusal = texture->report.message;
      }
      texture->report.seconds = seconds[p - first];
      r.planes.push_back(texture->report);
      textures->push_back(std::move(*texture));
    }
  }
  Progress(options, stage, static_cast<int>(planes.size()), static_cast<int>(planes.size()));
  if (!planes.empty() && refused == planes.size()) {
    r.message = "no plane could be textured (" + std::to_string(refused) + " refused), e.g. " +
                first_refusal;
    return Error{r.message};
  }
  return Ok{};
}

// The window openings found in the walls' finished textures, each with its host plane's index.
// Refused planes (grey) are not searched; a plane whose search throws is named in
// r.window_messages and the others searched.
std::vector<std::pair<size_t, texture_detail::WindowOpening>> FindOpenings(
    const SpatialDatabase& db, const std::vector<TexturePlane>& planes,
    const std::vector<PlaneTexture>& textures, const TextureOptions& options, TextureReport& r) {
  std::vector<std::pair<size_t, texture_detail::WindowOpening>> openings;
  for (size_t p = 0; p < planes.size(); ++p) {
    if (planes[p].plane < 0 || !textures[p].report.ok) continue;
    try {
      for (auto& o : texture_detail::FindWindowOpenings(db.cad(), planes[p], textures[p].bgr,
                                                        textures[p].mask, options,
                                                        &r.windows_considered, &r.window_messages))
        openings.emplace_back(p, std::move(o));
    } catch (const std::exception& e) {
      r.window_messages.push_back(planes[p].ChartName() + ": window search threw: " + e.what());
    }
  }
  return openings;
}

// An opening's charts textured in order; stops after the glass (the first) when nothing shows it.
// Errors: an unreadable image or an exception (the caller leaves this opening closed); cancelled.
Status TextureOpeningCharts(const SpatialDatabase& db, const std::vector<TexturePlane>& charts,
                            const TextureOptions& options, KeyframeImageCache& images,
                            const texture_detail::ViewCorrections* corrected,
                            std::vector<PlaneTexture>* charts_textured) {
  for (const TexturePlane& chart : charts) {
    const auto chart_start = Clock::now();
    auto texture = TextureOnePlane(db, chart, options, images, corrected);
    if (!texture) return texture.error();
    texture->report.seconds = std::chrono::duration<double>(Clock::now() - chart_start).count();
    charts_textured->push_back(std::move(*texture));
    if (charts_textured->size() == 1 && (*charts_textured)[0].report.textured_texels == 0)
      break;  // the glass
  }
  return Ok{};
}

// An opening's charts, textured as window_<provisional>_<part>, renamed window_<n>_<part>.
void RenumberOpeningCharts(int provisional, int n, std::vector<TexturePlane>* charts,
                           std::vector<PlaneTexture>* textured) {
  const std::string from = "window_" + std::to_string(provisional) + "_";
  const std::string to = "window_" + std::to_string(n) + "_";
  auto rename = [&](std::string* name) {
    if (name->rfind(from, 0) == 0) name->replace(0, from.size(), to);
  };
  for (TexturePlane& chart : *charts) rename(&chart.name);
  for (PlaneTexture& texture : *textured) {
    rename(&texture.report.name);
    rename(&texture.report.message);
  }
}

// Window openings: found in the walls' finished textures, then their glass and reveals textured.
// A window whose glass no keyframe sees through the opening stays closed (a grey box would
// replace a wall texture that shows it).
Status OpenWindows(const SpatialDatabase& db, const TextureOptions& options,
                   KeyframeImageCache& images, const texture_detail::ViewCorrections* corrected,
                   TextureReport& r, std::vector<TexturePlane>* planes,
                   std::vector<PlaneTexture>* textures) {
  auto openings = FindOpenings(db, *planes, *textures, options, r);
  std::vector<TexturePlane> insert_planes;
  std::vector<PlaneTexture> insert_textures;
  // Openings are textured side by side (their charts are small), kSideBySideBatch at a time, under
  // provisional numbers (their index); the ones opened are numbered in order afterwards.
  for (size_t first = 0; first < openings.size(); first += kSideBySideBatch) {
    Progress(options, "windows", static_cast<int>(first), static_cast<int>(openings.size()));
    if (Cancelled(options, r)) return Error{r.message};
    const size_t last = std::min(openings.size(), first + kSideBySideBatch);
    std::vector<std::vector<TexturePlane>> charts(last - first);
    std::vector<std::vector<PlaneTexture>> textured(last - first);
    std::vector<Status> status(last - first, Ok{});
    ForCharts(first, last, true, options, [&](size_t i, const TextureOptions& o) {
      const auto& [host, opening] = openings[i];
      charts[i - first] = texture_detail::OpeningCharts(
          db, (*planes)[host], opening, static_cast<int>(i), o.region.frustum_samples_per_side);
      status[i - first] =
          TextureOpeningCharts(db, charts[i - first], o, images, corrected, &textured[i - first]);
    });
    for (size_t i = first; i < last; ++i) {
      const auto& [host, o] = openings[i];
      const std::string& element = db.cad().elements[o.element].name;
      const std::string who = element.empty() ? "(unnamed window)" : element;
      if (const Status& s = status[i - first]; !s) {
        if (s.error().message == texture_detail::kCancelledMessage) {
          r.message = s.error().message;
          return s.error();
        }
        r.window_messages.push_back(who + ": refused, left closed: " + s.error().message);
        continue;
      }
      std::vector<PlaneTexture>& charts_textured = textured[i - first];
      if (charts_textured.empty() || charts_textured[0].report.textured_texels == 0) {
        r.window_messages.push_back(who + ": no keyframe sees its glass through the opening");
        continue;
      }
      (*planes)[host].holes.push_back(o.hole);
      RenumberOpeningCharts(static_cast<int>(i), r.windows_opened, &charts[i - first],
                            &charts_textured);
      ++r.windows_opened;
      for (size_t c = 0; c < charts[i - first].size(); ++c) {
        insert_textures.push_back(std::move(charts_textured[c]));
        insert_planes.push_back(std::move(charts[i - first][c]));
      }
    }
  }
  Progress(options, "windows", static_cast<int>(openings.size()),
           static_cast<int>(openings.size()));
  for (size_t i = 0; i < insert_planes.size(); ++i) {
    r.planes.push_back(insert_textures[i].report);
    textures->push_back(std::move(insert_textures[i]));
    planes->push_back(std::move(insert_planes[i]));
  }
  return Ok{};
}

// The atlas's size, success and the one-line summary.
void SummarizeReport(const TexturedModel& model, const TextureOptions& options, TextureReport& r) {
  r.atlas_width = model.atlas_width;
  r.atlas_height = model.atlas_height;
  r.success = true;
  int failed = 0;
  for (const auto& p : r.planes) failed += p.ok ? 0 : 1;
  r.message = std::to_string(r.planes.size()) + " planes textured (" +
              TextureMethodName(options.method) + ")" +
              (failed ? ", " + std::to_string(failed) + " without texture" : "");
}

}  // namespace

Result<TexturedModel> TextureRegion(const SpatialDatabase& db, const TextureOptions& options,
                                    TextureReport* report) {
  const auto start = Clock::now();
  TextureReport local;
  TextureReport& r = report ? *report : local;
  r = TextureReport{};
  r.method = options.method;
  if (Status s = options.Check(); !s) {
    r.message = s.error().message;
    return s.error();
  }
  PLUMBLINE_CHECK(options.texel_size_m > 0 && std::isfinite(options.texel_size_m),
                  "texel size must be positive");

  Progress(options, "planes", 0, 1);
  // CAD face charts are the ortho method's: the paper's stitches fitted planes only.
  RegionOptions region = options.region;
  if (options.method != TextureMethod::kOrtho) region.cad_face_charts = false;
  auto planes = FindTexturePlanes(db, region);
  if (!planes) {
    r.message = planes.error().message;
    return planes.error();
  }
  Progress(options, "planes", 1, 1);

  KeyframeImageCache images(db, options.image_cache_bytes);
  // Photometric view alignment: one image-space correction per keyframe, for every ortho chart.
  std::optional<texture_detail::ViewCorrections> corrections;
  if (options.method == TextureMethod::kOrtho && options.align_views) {
    auto aligned = texture_detail::AlignViews(db, *planes, options, images, &r.alignment);
    if (!aligned) {
      r.message = aligned.error().message;
      return aligned.error();
    }
    corrections = std::move(*aligned);
  }
  const texture_detail::ViewCorrections* corrected = corrections ? &*corrections : nullptr;
  std::vector<PlaneTexture> textures;
  if (Status s = TextureEachPlane(db, *planes, options, images, corrected, r, &textures); !s)
    return s.error();
  if (options.method == TextureMethod::kOrtho && options.window_openings)
    if (Status s = OpenWindows(db, options, images, corrected, r, &*planes, &textures); !s)
      return s.error();

  if (Cancelled(options, r)) return Error{r.message};
  Progress(options, "atlas", 0, 1);
  auto model = texture_detail::PackAtlas(*planes, textures, options);
  if (!model) {
    r.message = model.error().message;
    return model.error();
  }
  Progress(options, "atlas", 1, 1);
  SummarizeReport(*model, options, r);
  r.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  return model;
}

}  // namespace plumbline
