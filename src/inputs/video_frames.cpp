// ExtractVideoFrames in two passes over the video: measure the sharpness of every candidate, pick,
// then decode again and write only the picked frames. Two decodes cost less than holding or
// writing every candidate (a 10-minute 4K video has ~1800 candidates at every = 10).
#include "plumbline/inputs/video_frames.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>

#include "staging_folder.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;

struct Candidate {
  int frame = 0;         // index in the video
  double sharpness = 0;  // variance of the Laplacian
};

double VarianceOfLaplacian(const cv::Mat& frame) {
  cv::Mat gray, laplacian;
  if (frame.channels() == 1) {
    gray = frame;
  } else {
    cv::cvtColor(frame, gray, frame.channels() == 4 ? cv::COLOR_BGRA2GRAY : cv::COLOR_BGR2GRAY);
  }
  cv::Laplacian(gray, laplacian, CV_64F);
  cv::Scalar mean, stddev;
  cv::meanStdDev(laplacian, mean, stddev);
  return stddev[0] * stddev[0];
}

double Median(std::vector<double> values) {
  const std::size_t n = values.size(), mid = n / 2;
  std::nth_element(values.begin(), values.begin() + mid, values.end());
  if (n % 2 == 1) return values[mid];
  const double upper = values[mid];
  return 0.5 * (*std::max_element(values.begin(), values.begin() + mid) + upper);
}

// Opens the video, naming the file when OpenCV cannot read it.
Status Open(cv::VideoCapture& capture, const fs::path& video) {
  if (!capture.open(video.string()))
    return Error{video.string() +
                 ": cannot open as a video (not a video, or a codec OpenCV lacks)"};
  return Ok{};
}

// Decodes the opened video front to back; on_frame(index, frame) gets the decoded image of the
// frames want(index) asks for. Returns the number of frames, or an Error naming the file.
template <class Want, class OnFrame>
Result<int> Decode(cv::VideoCapture& capture, const fs::path& video,
                   const VideoFramesOptions& options, int& done, int total, Want want,
                   OnFrame on_frame) {
  cv::Mat frame;
  int index = 0;
  for (; capture.grab(); ++index) {
    if (options.cancelled && options.cancelled()) return Error{"cancelled"};
    if (want(index)) {
      if (!capture.retrieve(frame) || frame.empty())
        return Error{video.string() + ": frame " + std::to_string(index) + " does not decode"};
      if (auto s = on_frame(index, frame); !s) return s.error();
    }
    if (options.progress) options.progress(++done, std::max(total, done));
  }
  return index;
}

// Which candidates to keep: the sharp ones, then at most max_frames spread evenly over them.
std::vector<int> Pick(const std::vector<Candidate>& candidates, const VideoFramesOptions& options,
                      int& dropped_blurred) {
  std::vector<double> sharpness;
  for (const Candidate& c : candidates) sharpness.push_back(c.sharpness);
  const double threshold = options.blur_ratio * Median(sharpness);
  std::vector<int> sharp;
  for (const Candidate& c : candidates)
    if (c.sharpness >= threshold) sharp.push_back(c.frame);
  dropped_blurred = static_cast<int>(candidates.size() - sharp.size());
  const std::size_t n = sharp.size(), m = static_cast<std::size_t>(options.max_frames);
  if (n <= m) return sharp;
  std::vector<int> picked;
  for (std::size_t j = 0; j < m; ++j) {
    const double at = m == 1 ? 0.5 * (n - 1) : double(j) * double(n - 1) / double(m - 1);
    picked.push_back(sharp[static_cast<std::size_t>(std::lround(at))]);
  }
  return picked;
}

std::string FrameName(int frame, int digits) {
  char name[64];
  std::snprintf(name, sizeof name, "frame_%0*d.jpg", digits, frame);
  return name;
}

Status CheckOutDir(const fs::path& out_dir) {
  std::error_code ec;
  if (!fs::exists(out_dir, ec)) return Ok{};
  if (!fs::is_directory(out_dir, ec))
    return Error{out_dir.string() + ": exists and is not a folder"};
  if (!fs::is_empty(out_dir, ec))
    return Error{out_dir.string() + ": is not empty; choose an empty or new folder for the frames"};
  return Ok{};
}

}  // namespace

Status VideoFramesOptions::Check() const {
  if (every < 1) return Error{"video frame options: every must be >= 1"};
  if (max_frames < 1) return Error{"video frame options: max_frames must be >= 1"};
  if (!(blur_ratio >= 0.0 && blur_ratio <= 1.0))
    return Error{"video frame options: blur_ratio must be in [0, 1]"};
  return Ok{};
}

VideoFramesReport ExtractVideoFrames(const fs::path& video, const fs::path& out_dir_in,
                                     const VideoFramesOptions& options) {
  VideoFramesReport report;
  auto fail = [&](const Error& e) {
    report.cancelled = e.message == "cancelled";
    report.images.clear();
    report.message = e.message;
    return report;
  };
  if (auto s = options.Check(); !s) return fail(s.error());
  std::error_code ec;
  if (!fs::is_regular_file(video, ec)) return fail({video.string() + ": no such video file"});
  const fs::path out_dir = NormalOutDir(out_dir_in);
  if (auto s = CheckOutDir(out_dir); !s) return fail(s.error());

  // Pass 1: sharpness of every candidate.
  cv::VideoCapture measure;
  if (auto s = Open(measure, video); !s) return fail(s.error());
  const int expected = std::max(0, static_cast<int>(measure.get(cv::CAP_PROP_FRAME_COUNT)));
  int done = 0;
  std::vector<Candidate> candidates;
  auto frames = Decode(
      measure, video, options, done, 2 * expected, [&](int i) { return i % options.every == 0; },
      [&](int i, const cv::Mat& frame) -> Status {
        candidates.push_back({i, VarianceOfLaplacian(frame)});
        return Ok{};
      });
  if (!frames) return fail(frames.error());
  measure.release();
  report.frames_in_video = *frames;
  report.candidates = static_cast<int>(candidates.size());
  if (*frames == 0) return fail({video.string() + ": no frame decodes (empty or corrupt video?)"});
  const std::vector<int> picked = Pick(candidates, options, report.dropped_blurred);

  // Pass 2: write the picked frames into the staging folder.
  StagingFolder staging(out_dir);
  if (auto s = staging.Create(); !s) return fail(s.error());
  const int digits = std::max(6, static_cast<int>(std::to_string(*frames - 1).size()));
  const std::vector<int> jpeg = {cv::IMWRITE_JPEG_QUALITY, 95};
  std::size_t next = 0;
  cv::VideoCapture write;
  if (auto s = Open(write, video); !s) return fail(s.error());
  auto written = Decode(
      write, video, options, done, 2 * *frames,
      [&](int i) { return next < picked.size() && picked[next] == i; },
      [&](int i, const cv::Mat& frame) -> Status {
        const std::string name = FrameName(i, digits);
        if (!cv::imwrite((staging.path() / name).string(), frame, jpeg))
          return Error{(out_dir / name).string() + ": cannot write the frame (disk full?)"};
        report.images.push_back(name);
        ++next;
        return Ok{};
      });
  if (!written) return fail(written.error());
  if (next != picked.size())
    return fail({video.string() + ": decoded fewer frames the second time (" +
                 std::to_string(*written) + " of " + std::to_string(*frames) + ")"});
  if (auto s = staging.Commit(); !s) return fail(s.error());
  report.success = true;
  return report;
}

}  // namespace plumbline
