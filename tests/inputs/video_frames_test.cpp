// ExtractVideoFrames on a short synthetic MJPG video with a few heavily blurred frames.
#include "plumbline/inputs/video_frames.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/videoio.hpp>
#include <set>

namespace plumbline {
namespace {

namespace fs = std::filesystem;

using test::TempDir;

constexpr int kFrames = 30;
const std::set<int> kBlurred = {7, 10, 22};

// 30 frames of 320x240 coloured discs panning 4 px a frame; the kBlurred frames get a heavy
// Gaussian blur (sigma 6 px), as a fast pan or lost focus would.
fs::path WriteVideo(const fs::path& dir) {
  cv::RNG rng(3);
  cv::Mat scene(240, 480, CV_8UC3, cv::Scalar(120, 120, 120));
  for (int i = 0; i < 500; ++i)
    cv::circle(scene, {rng.uniform(0, 480), rng.uniform(0, 240)}, rng.uniform(2, 12),
               cv::Scalar(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256)),
               cv::FILLED);
  const fs::path path = dir / "walk.avi";
  cv::VideoWriter writer(path.string(), cv::VideoWriter::fourcc('M', 'J', 'P', 'G'), 10,
                         cv::Size(320, 240));
  EXPECT_TRUE(writer.isOpened());
  for (int f = 0; f < kFrames; ++f) {
    cv::Mat frame = scene(cv::Rect(4 * f, 0, 320, 240)).clone();
    if (kBlurred.count(f)) cv::GaussianBlur(frame, frame, cv::Size(0, 0), 6.0);
    writer.write(frame);
  }
  return path;
}

std::vector<std::string> Names(const std::vector<int>& frames) {
  std::vector<std::string> names;
  char buf[32];
  for (int f : frames) {
    std::snprintf(buf, sizeof buf, "frame_%06d.jpg", f);
    names.push_back(buf);
  }
  return names;
}

std::vector<std::string> FilesIn(const fs::path& dir) {
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(dir)) files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  return files;
}

TEST(ExtractVideoFrames, EveryFrameDropsTheBlurredOnes) {
  TempDir tmp("video-test");
  const fs::path video = WriteVideo(tmp.path());
  VideoFramesOptions options;
  options.every = 1;
  int last_done = 0, last_total = 0;
  options.progress = [&](int done, int total) {
    EXPECT_GT(done, last_done);
    EXPECT_LE(done, total);
    last_done = done;
    last_total = total;
  };
  const fs::path out = tmp.path() / "frames";
  const VideoFramesReport r = ExtractVideoFrames(video, out, options);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.frames_in_video, kFrames);
  EXPECT_EQ(r.candidates, kFrames);
  EXPECT_EQ(r.dropped_blurred, 3);
  std::vector<int> sharp;
  for (int f = 0; f < kFrames; ++f)
    if (!kBlurred.count(f)) sharp.push_back(f);
  EXPECT_EQ(r.images, Names(sharp));
  EXPECT_EQ(FilesIn(out), r.images);  // name order is capture order
  EXPECT_EQ(last_done, 2 * kFrames);  // decoded twice: measure, then write
  EXPECT_EQ(last_total, 2 * kFrames);
  const cv::Mat first = cv::imread((out / r.images[0]).string());
  EXPECT_EQ(first.cols, 320);
  EXPECT_EQ(first.rows, 240);
  // Nothing but the result beside it: the staging folder was renamed.
  EXPECT_EQ(FilesIn(tmp.path()), (std::vector<std::string>{"frames", "walk.avi"}));
}

TEST(ExtractVideoFrames, EveryNthAndMaxFramesSpreadEvenly) {
  TempDir tmp("video-test");
  const fs::path video = WriteVideo(tmp.path());
  VideoFramesOptions options;
  options.every = 5;  // candidates 0, 5, 10 (blurred), 15, 20, 25
  VideoFramesReport r = ExtractVideoFrames(video, tmp.path() / "every5", options);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.candidates, 6);
  EXPECT_EQ(r.dropped_blurred, 1);
  EXPECT_EQ(r.images, Names({0, 5, 15, 20, 25}));

  // 27 sharp frames, 4 wanted: positions 0, 8.67, 17.33, 26 of the sharp list, first and last kept.
  options.every = 1;
  options.max_frames = 4;
  r = ExtractVideoFrames(video, tmp.path() / "four", options);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.images, Names({0, 11, 19, 29}));
  EXPECT_EQ(FilesIn(tmp.path() / "four"), r.images);

  // blur_ratio 0 keeps every candidate; an existing empty folder is fine.
  options.max_frames = 300;
  options.blur_ratio = 0;
  fs::create_directories(tmp.path() / "empty");
  r = ExtractVideoFrames(video, tmp.path() / "empty", options);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.dropped_blurred, 0);
  EXPECT_EQ(r.images.size(), static_cast<std::size_t>(kFrames));
}

TEST(ExtractVideoFrames, NotAVideoIsAClearErrorAndWritesNothing) {
  TempDir tmp("video-test");
  const fs::path fake = tmp.path() / "holiday.mp4";
  std::ofstream(fake) << "this is a text file, not a video\n";
  const fs::path out = tmp.path() / "frames";
  VideoFramesReport r = ExtractVideoFrames(fake, out, {});
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("holiday.mp4"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("video"), std::string::npos) << r.message;
  EXPECT_TRUE(r.images.empty());
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(FilesIn(tmp.path()), std::vector<std::string>{"holiday.mp4"});

  r = ExtractVideoFrames(tmp.path() / "missing.avi", out, {});
  EXPECT_NE(r.message.find("missing.avi: no such video file"), std::string::npos) << r.message;
  EXPECT_FALSE(fs::exists(out));
}

TEST(ExtractVideoFrames, RefusesAFullFolderAndBadOptions) {
  TempDir tmp("video-test");
  const fs::path video = WriteVideo(tmp.path());
  fs::create_directories(tmp.path() / "full");
  std::ofstream(tmp.path() / "full" / "keep.jpg") << "x";
  VideoFramesReport r = ExtractVideoFrames(video, tmp.path() / "full", {});
  EXPECT_NE(r.message.find("full: is not empty"), std::string::npos) << r.message;
  EXPECT_EQ(FilesIn(tmp.path() / "full"), std::vector<std::string>{"keep.jpg"});

  VideoFramesOptions bad;
  bad.every = 0;
  EXPECT_NE(ExtractVideoFrames(video, tmp.path() / "x", bad).message.find("every"),
            std::string::npos);
  bad = {};
  bad.max_frames = 0;
  EXPECT_NE(bad.Check().error().message.find("max_frames"), std::string::npos);
  bad = {};
  bad.blur_ratio = 1.5;
  EXPECT_NE(bad.Check().error().message.find("blur_ratio"), std::string::npos);
  EXPECT_TRUE(VideoFramesOptions{}.Check().ok());
}

TEST(ExtractVideoFrames, CancelWritesNothing) {
  TempDir tmp("video-test");
  const fs::path video = WriteVideo(tmp.path());
  VideoFramesOptions options;
  options.every = 1;
  int frames_seen = 0;
  options.progress = [&](int, int) { ++frames_seen; };
  options.cancelled = [&] { return frames_seen >= 40; };  // during the writing pass
  const VideoFramesReport r = ExtractVideoFrames(video, tmp.path() / "frames", options);
  EXPECT_FALSE(r.success);
  EXPECT_TRUE(r.cancelled);
  EXPECT_TRUE(r.images.empty());
  EXPECT_FALSE(fs::exists(tmp.path() / "frames"));
  EXPECT_EQ(FilesIn(tmp.path()), std::vector<std::string>{"walk.avi"});
}

}  // namespace
}  // namespace plumbline
