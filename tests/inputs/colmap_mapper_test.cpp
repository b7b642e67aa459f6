// RunColmapMapper against a fake `colmap` (a bash script printing lines captured from real
// COLMAP 3.8 runs), and once against the real colmap on synthetic photos of a textured plane.
#include "plumbline/inputs/colmap_mapper.hpp"
#include "temp_dir.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdlib>
#include <fstream>
#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <sstream>

#include "plumbline/inputs/subprocess.hpp"
#include "plumbline/slam/map_io.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;

// A fresh folder per test, removed at the end.
using test::TempDir;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// What the fake does. models: registered-image counts of sparse/0, sparse/1, ... ("" = the mapper
// fails as COLMAP does when nothing matches); fail_at / sleep_at: a subcommand that fails with
// exit code 3 / sleeps 30 s after its first line.
struct FakeColmap {
  FakeColmap(std::string models, std::string fail_at = "", std::string sleep_at = "",
             std::string crash_at = "")
      : models(std::move(models)),
        fail_at(std::move(fail_at)),
        sleep_at(std::move(sleep_at)),
        crash_at(std::move(crash_at)) {}
  std::string models, fail_at, sleep_at, crash_at;  // crash_at: dies of SIGSEGV
};

// Writes the fake as <dir>/<name>; every call is appended to <dir>/calls.txt.
fs::path WriteFake(const fs::path& dir, const FakeColmap& fake,
                   const std::string& name = "colmap") {
  const fs::path script = dir / name;
  std::ofstream out(script);
  out << "#!/bin/bash\n"
      << "CALLS='" << (dir / "calls.txt").string() << "'\n"
      << "MODELS='" << fake.models << "'\nFAIL_AT='" << fake.fail_at << "'\nSLEEP_AT='"
      << fake.sleep_at << "'\nCRASH_AT='" << fake.crash_at << "'\n"
      << R"SH(echo "$* QT=$QT_QPA_PLATFORM" >> "$CALLS"
cmd=$1; shift
arg() { local want=$1; shift; while [ $# -gt 0 ]; do [ "$1" = "$want" ] && { echo "$2"; return; }; shift; done; }
if [ "$cmd" = "$SLEEP_AT" ]; then echo "Processed file [1/8]"; sleep 30; fi
if [ "$cmd" = "$CRASH_AT" ]; then echo "Registering image #5 (3)"; kill -SEGV $$; fi
if [ "$cmd" = "$FAIL_AT" ]; then
  echo "Matching image [1/8] in 0.573s"; echo "ERROR: fake failure: database is locked" >&2; exit 3
fi
case $cmd in
  feature_extractor)
    db=$(arg --database_path "$@"); cp "$(arg --image_list_path "$@")" "$db"; n=$(wc -l < "$db"); i=0
    echo "Feature extraction"
    while read -r name; do i=$((i+1))
      printf 'Processed file [%d/%d]\n  Name:            %s\n  Dimensions:      640 x 480\n' $i $n "$name"
      printf '  Camera:          #1 - OPENCV\n  Focal Length:    768.00px\n  Features:        1568\n'
    done < "$db"
    echo "Elapsed time: 0.037 [minutes]";;
  sequential_matcher)
    n=$(wc -l < "$(arg --database_path "$@")")
    for i in $(seq 1 $n); do echo "Matching image [$i/$n] in 0.460s"; done;;
  exhaustive_matcher)
    for i in 1 2; do for j in 1 2; do echo "Matching block [$i/2, $j/2] in 0.000s"; done; done;;
  mapper)
    db=$(arg --database_path "$@"); out=$(arg --output_path "$@"); n=$(wc -l < "$db")
    echo "Loading images... $n in 0.001s (connected $n)"
    if [ -z "$MODELS" ]; then
      echo "WARNING: No images with matches found in the database."; echo
      echo "ERROR: failed to create sparse model" >&2; exit 1
    fi
    start=1; k=0
    for size in $MODELS; do
      mkdir -p "$out/$k"; sed -n "${start},$((start+size-1))p" "$db" > "$out/$k/names.txt"
      printf "\x$(printf %02x $size)\x00\x00\x00\x00\x00\x00\x00" > "$out/$k/images.bin"
      echo "Initializing with image pair #1 and #2"
      for r in $(seq 3 $size); do echo "Registering image #$r ($r)"; done
      start=$((start+size)); k=$((k+1))
    done;;
  model_converter)
    in=$(arg --input_path "$@"); out=$(arg --output_path "$@"); n=$(wc -l < "$in/names.txt")
    printf '# Camera list\n1 PINHOLE 640 480 500 500 320 240\n' > "$out/cameras.txt"
    { echo "# Image list"; i=0
      while read -r name; do i=$((i+1)); echo "$i 1 0 0 0 0.$i 0 0 1 $name"; echo "100 120 1 300 320 2"; done
    } < "$in/names.txt" > "$out/images.txt"
    t1=""; t2=""; for i in $(seq 1 $n); do t1="$t1 $i 0"; t2="$t2 $i 1"; done
    printf '# 3D point list\n1 0.1 0.2 5 200 100 50 0.5%s\n2 -0.3 0.1 6 20 30 40 0.4%s\n' "$t1" "$t2" > "$out/points3D.txt";;
  *) echo "unknown command $cmd" >&2; exit 2;;
esac
)SH";
  out.close();
  fs::permissions(script, fs::perms::owner_all);
  return script;
}

// An image folder of empty files with the given names (the fake never opens them), plus files
// the driver must skip: a text file and an image in a sub-folder.
fs::path MakeImages(const fs::path& dir, const std::vector<std::string>& names) {
  const fs::path images = dir / "images";
  fs::create_directories(images / "sub");
  for (const std::string& n : names) std::ofstream(images / n) << "x";
  std::ofstream(images / "notes.txt") << "not an image";
  std::ofstream(images / "sub" / "deep.jpg") << "x";
  return images;
}

const std::vector<std::string> kNine = {"a_00.jpg", "a_01.jpg", "a_02.jpg", "a_03.jpg", "a_04.jpg",
                                        "a_05.jpg", "a_06.jpg", "b.PNG",    "c.tiff"};

TEST(ParseColmapProgress, RealColmapLines) {
  // Captured from Debian colmap 3.8 (feature_extractor, sequential_matcher, exhaustive_matcher
  // with --ExhaustiveMatching.block_size 3, mapper) on 8 synthetic 640x480 images.
  struct Case {
    std::string line;
    int done, total;
  };
  const std::vector<Case> cases = {{"Processed file [1/8]", 1, 8},
                                   {"Processed file [8/8]", 8, 8},
                                   {"Matching image [3/8] in 0.460s", 3, 8},
                                   {"Matching image [8/8] in 0.000s", 8, 8},
                                   {"Matching block [1/1, 1/1] in 0.000s", 1, 1},
                                   {"Matching block [2/3, 1/3] in 0.000s", 4, 9},
                                   {"Matching block [3/3, 3/3] in 0.000s", 9, 9},
                                   {"Initializing with image pair #4 and #6", 2, 0},
                                   {"Registering image #5 (3)", 3, 0},
                                   {"Registering image #8 (8)", 8, 0}};
  for (const Case& c : cases) {
    const auto p = ParseColmapProgress("stage", c.line);
    ASSERT_TRUE(p.has_value()) << c.line;
    EXPECT_EQ(p->stage, "stage");
    EXPECT_EQ(p->done, c.done) << c.line;
    EXPECT_EQ(p->total, c.total) << c.line;
    EXPECT_EQ(p->line, c.line);
  }
  for (const char* other :
       {"  Name:            img_01.jpg", "  Features:        1568", "Elapsed time: 0.037 [minutes]",
        "Loading images... 8 in 0.001s (connected 8)", "  => Image sees 478 / 1251 points",
        "  => Could not register, trying another image.", "Finding good initial image pair",
        "==============================================================================", "",
        "ERROR: failed to create sparse model", "Processed file [99999999999/8]"})
    EXPECT_FALSE(ParseColmapProgress("map", other).has_value()) << other;
}

TEST(ColmapOptions, CheckNamesTheBadOption) {
  EXPECT_TRUE(ColmapOptions{}.Check().ok());
  auto bad = [](auto change) {
    ColmapOptions o;
    change(o);
    auto s = o.Check();
    return s.ok() ? std::string() : s.error().message;
  };
  EXPECT_NE(bad([](ColmapOptions& o) { o.matcher = "fast"; }).find("matcher"), std::string::npos);
  EXPECT_NE(bad([](ColmapOptions& o) { o.camera_model = "PERSPECTIVE"; }).find("camera_model"),
            std::string::npos);
  EXPECT_NE(bad([](ColmapOptions& o) { o.threads = -1; }).find("threads"), std::string::npos);
  EXPECT_NE(bad([](ColmapOptions& o) { o.max_num_features = 0; }).find("max_num_features"),
            std::string::npos);
  EXPECT_NE(bad([](ColmapOptions& o) { o.min_model_images = 0; }).find("min_model_images"),
            std::string::npos);
  EXPECT_TRUE(bad([](ColmapOptions& o) { o.camera_model = "FULL_OPENCV"; }).empty());
  EXPECT_NE(bad([](ColmapOptions& o) { o.camera_params = "500;320"; }).find("camera_params"),
            std::string::npos);
  EXPECT_NE(bad([](ColmapOptions& o) { o.refine_intrinsics = false; }).find("camera_params"),
            std::string::npos);
}

TEST(RunColmapMapper, OneModelWithProgressIndexAndLeftOutImage) {
  TempDir tmp("colmap-test");
  const fs::path images = MakeImages(tmp.path(), kNine);
  ColmapOptions options;
  options.program = WriteFake(tmp.path(), {"8"}).string();
  std::vector<ColmapProgress> progress;
  options.progress = [&](const ColmapProgress& p) { progress.push_back(p); };
  const fs::path out = tmp.path() / "maps" / "run1";  // "maps" does not exist yet
  const ColmapReport r = RunColmapMapper(images, out, options);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_FALSE(r.cancelled);
  EXPECT_EQ(r.images_in_folder, 9);  // notes.txt and sub/deep.jpg are not counted

  // Progress: 9 "Processed file", 9 "Matching image", mapper 2..8 of 9, one conversion.
  std::map<std::string, std::vector<std::pair<int, int>>> by_stage;
  for (const ColmapProgress& p : progress) by_stage[p.stage].emplace_back(p.done, p.total);
  ASSERT_EQ(by_stage["extract"].size(), 9u);
  EXPECT_EQ(by_stage["extract"].front(), std::make_pair(1, 9));
  EXPECT_EQ(by_stage["extract"].back(), std::make_pair(9, 9));
  ASSERT_EQ(by_stage["match"].size(), 9u);
  EXPECT_EQ(by_stage["match"][2], std::make_pair(3, 9));
  ASSERT_EQ(by_stage["map"].size(), 7u);
  EXPECT_EQ(by_stage["map"].front(), std::make_pair(2, 9));  // total filled from the folder
  EXPECT_EQ(by_stage["map"].back(), std::make_pair(8, 9));
  ASSERT_EQ(by_stage["convert"].size(), 1u);
  EXPECT_EQ(by_stage["convert"][0], std::make_pair(1, 1));
  EXPECT_EQ(progress.front().line, "Processed file [1/9]");

  ASSERT_EQ(r.models.size(), 1u);
  EXPECT_EQ(r.models[0].folder, out / "models" / "0");
  EXPECT_EQ(r.models[0].images, std::vector<std::string>(kNine.begin(), kNine.begin() + 8));
  EXPECT_EQ(r.models[0].points, 2u);
  EXPECT_EQ(r.images_left_out, std::vector<std::string>{"c.tiff"});
  EXPECT_TRUE(r.dropped_models.empty());
  for (const char* stage : {"extract", "match", "map", "convert"})
    EXPECT_EQ(r.stage_seconds.count(stage), 1u) << stage;

  for (const char* f : {"database.db", "sparse/0/images.bin", "models/0/cameras.txt",
                        "models/0/images.txt", "models/0/points3D.txt", "colmap.log", "map.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  EXPECT_FALSE(fs::exists(out / "image_list.txt"));
  EXPECT_EQ(r.log_file, out / "colmap.log");
  EXPECT_NE(Slurp(r.log_file).find("Registering image #8 (8)"), std::string::npos);
  EXPECT_EQ(std::distance(fs::directory_iterator(out.parent_path()), fs::directory_iterator{}), 1)
      << "the work folder was renamed, nothing else is left beside out_dir";

  const auto index = nlohmann::json::parse(Slurp(out / "map.json"));
  EXPECT_EQ(index["format"], "plumbline-colmap-maps");
  ASSERT_EQ(index["models"].size(), 1u);
  EXPECT_EQ(index["models"][0]["folder"], "models/0");
  EXPECT_EQ(index["models"][0]["images"].get<std::vector<std::string>>(), r.models[0].images);
  EXPECT_EQ(index["models"][0]["points"], 2);
  EXPECT_EQ(index["images_left_out"].get<std::vector<std::string>>(), r.images_left_out);

  // The fake's text model is valid COLMAP text for plumbline's reader.
  auto map = ReadColmapText(r.models[0].folder);
  ASSERT_TRUE(map.ok()) << map.error().message;
  EXPECT_EQ(map->keyframes.size(), 8u);
  EXPECT_EQ(map->points.size(), 2u);

  // What COLMAP was asked: CPU only, all cores, headless, the options' camera model.
  const std::string calls = Slurp(tmp.path() / "calls.txt");
  for (const char* a :
       {"feature_extractor --database_path database.db --image_path", "--image_list_path",
        "--ImageReader.single_camera 1 --ImageReader.camera_model RADIAL",
        "--SiftExtraction.use_gpu 0 --SiftExtraction.num_threads -1",
        "--SiftExtraction.max_num_features 4096",
        "sequential_matcher --database_path database.db --SiftMatching.use_gpu 0 "
        "--SiftMatching.num_threads -1",
        "mapper --database_path database.db", "--output_path sparse --Mapper.num_threads -1",
        "model_converter --input_path sparse/0 --output_path models/0 --output_type TXT",
        "QT=offscreen"})
    EXPECT_NE(calls.find(a), std::string::npos) << a << "\nin\n" << calls;
  EXPECT_EQ(calls.find("max_image_size"), std::string::npos);
  EXPECT_EQ(calls.find("camera_params"), std::string::npos);  // self-calibrated by default
  EXPECT_EQ(calls.find("ba_refine"), std::string::npos);
}

TEST(RunColmapMapper, SplitModelsAreOrderedAndSmallOnesDropped) {
  TempDir tmp("colmap-test");
  std::vector<std::string> names;
  for (int i = 10; i < 21; ++i) names.push_back(std::to_string(i) + ".jpg");
  const fs::path images = MakeImages(tmp.path(), names);
  ColmapOptions options;
  options.program = WriteFake(tmp.path(), {"3 5 2"}).string();
  options.matcher = "exhaustive";
  options.max_image_size = 1600;
  // A calibrated camera, kept fixed through COLMAP's bundle adjustment.
  options.camera_params = "500,320,180,-0.06,0.012";
  options.refine_intrinsics = false;
  std::vector<ColmapProgress> match;
  options.progress = [&](const ColmapProgress& p) {
    if (p.stage == "match") match.push_back(p);
  };
  const fs::path out = tmp.path() / "split";
  const ColmapReport r = RunColmapMapper(images, out, options);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_EQ(match.size(), 4u);  // "Matching block [i/2, j/2]"
  EXPECT_EQ(match[2].done, 3);
  EXPECT_EQ(match[2].total, 4);

  ASSERT_EQ(r.models.size(), 2u);
  EXPECT_EQ(r.models[0].folder, out / "models" / "1");  // 5 images: first
  EXPECT_EQ(r.models[0].images, std::vector<std::string>(names.begin() + 3, names.begin() + 8));
  EXPECT_EQ(r.models[1].folder, out / "models" / "0");
  EXPECT_EQ(r.models[1].images, std::vector<std::string>(names.begin(), names.begin() + 3));
  EXPECT_EQ(r.dropped_models, std::vector<std::string>{"sparse/2: 2 images (fewer than 3)"});
  EXPECT_EQ(r.images_left_out, std::vector<std::string>(names.begin() + 8, names.end()));
  EXPECT_TRUE(fs::exists(out / "sparse" / "2"));   // as the mapper wrote it
  EXPECT_FALSE(fs::exists(out / "models" / "2"));  // not converted

  const auto index = nlohmann::json::parse(Slurp(out / "map.json"));
  ASSERT_EQ(index["models"].size(), 2u);
  EXPECT_EQ(index["models"][0]["folder"], "models/1");
  EXPECT_EQ(index["models"][1]["folder"], "models/0");
  EXPECT_EQ(index["images_left_out"].size(), 3u);
  const std::string calls = Slurp(tmp.path() / "calls.txt");
  EXPECT_NE(calls.find("exhaustive_matcher --database_path database.db"), std::string::npos);
  EXPECT_NE(calls.find("--SiftExtraction.max_image_size 1600"), std::string::npos);
  EXPECT_NE(calls.find("--ImageReader.camera_params 500,320,180,-0.06,0.012"), std::string::npos);
  for (const char* flag :
       {"--Mapper.ba_refine_focal_length 0", "--Mapper.ba_refine_principal_point 0",
        "--Mapper.ba_refine_extra_params 0"})
    EXPECT_NE(calls.find(flag), std::string::npos) << flag;
}

// Nothing of a failed run is left: no out_dir and no work folder beside it.
void ExpectNothingLeft(const fs::path& out) {
  EXPECT_FALSE(fs::exists(out));
  for (const auto& e : fs::directory_iterator(out.parent_path()))
    EXPECT_EQ(e.path().filename().string().find(".partial"), std::string::npos) << e.path();
}

TEST(RunColmapMapper, FailingStepIsNamedWithItsLastOutput) {
  TempDir tmp("colmap-test");
  const fs::path images = MakeImages(tmp.path(), kNine);
  ColmapOptions options;
  options.program = WriteFake(tmp.path(), {"8", "sequential_matcher"}).string();
  const fs::path out = tmp.path() / "out";
  const ColmapReport r = RunColmapMapper(images, out, options);
  EXPECT_FALSE(r.success);
  EXPECT_FALSE(r.cancelled);
  EXPECT_NE(r.message.find("feature matching"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("sequential_matcher"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("exit code 3"), std::string::npos) << r.message;
  EXPECT_NE(r.message.find("ERROR: fake failure: database is locked"), std::string::npos)
      << r.message;
  EXPECT_TRUE(r.models.empty());
  ExpectNothingLeft(out);
  // The log survives in the temp folder for the user to read.
  ASSERT_FALSE(r.log_file.empty());
  EXPECT_NE(Slurp(r.log_file).find("database is locked"), std::string::npos);
  EXPECT_NE(r.message.find(r.log_file.string()), std::string::npos);
  fs::remove(r.log_file);
}

TEST(RunColmapMapper, KilledStepIsNamedWithItsSignal) {
  TempDir tmp("colmap-test");
  ColmapOptions options;
  options.program = WriteFake(tmp.path(), {"8", "", "", "mapper"}).string();
  const ColmapReport r =
      RunColmapMapper(MakeImages(tmp.path(), kNine), tmp.path() / "out", options);
  EXPECT_FALSE(r.success);
  EXPECT_NE(r.message.find("COLMAP mapping (colmap mapper) was killed by signal 11"),
            std::string::npos)
      << r.message;
  EXPECT_NE(r.message.find("Registering image #5 (3)"), std::string::npos) << r.message;
  ExpectNothingLeft(tmp.path() / "out");
  fs::remove(r.log_file);
}

TEST(RunSubprocess, SplitsLinesTeesTheLogAndPassesTheEnvironment) {
  TempDir tmp("colmap-test");
  SubprocessOptions sub;
  // '\r' and "\r\n" end lines too; stderr joins stdout; a last line without '\n' is kept.
  sub.argv = {"bash", "-c",
              "printf 'a\\rb\\r\\n%s\\n' \"$PLUMBLINE_X\"; echo err >&2; printf tail; exit 4"};
  sub.env = {{"PLUMBLINE_X", "from the parent"}};
  sub.working_dir = tmp.path();
  sub.log_file = tmp.path() / "run.log";
  std::vector<std::string> lines;
  sub.on_line = [&](const std::string& line) { lines.push_back(line); };
  const SubprocessResult r = RunSubprocess(sub);
  EXPECT_TRUE(r.started);
  EXPECT_EQ(r.exit_code, 4);
  EXPECT_EQ(r.signal, 0);
  EXPECT_FALSE(r.Succeeded());
  EXPECT_EQ(lines, (std::vector<std::string>{"a", "b", "from the parent", "err", "tail"}));
  EXPECT_EQ(Slurp(tmp.path() / "run.log"), "a\nb\nfrom the parent\nerr\ntail\n");

  sub.argv = {(tmp.path() / "no-such-program").string()};
  const SubprocessResult missing = RunSubprocess(sub);
  EXPECT_FALSE(missing.started);
  EXPECT_TRUE(missing.not_found);
  EXPECT_NE(missing.message.find("no-such-program: program not found"), std::string::npos);
  EXPECT_THROW(RunSubprocess(SubprocessOptions{}), std::logic_error);
}

TEST(RunColmapMapper, NothingReconstructedSaysSo) {
  TempDir tmp("colmap-test");
  const fs::path images = MakeImages(tmp.path(), kNine);
  ColmapOptions options;
  options.program = WriteFake(tmp.path(), {""}).string();
  const ColmapReport r = RunColmapMapper(images, tmp.path() / "out", options);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.message.rfind("COLMAP could not reconstruct: ", 0), 0u) << r.message;
  EXPECT_NE(r.message.find("No images with matches found"), std::string::npos) << r.message;
  ExpectNothingLeft(tmp.path() / "out");
  fs::remove(r.log_file);

  // Every model smaller than min_model_images is also "could not reconstruct".
  options.program = WriteFake(tmp.path(), {"2"}).string();
  const ColmapReport small = RunColmapMapper(images, tmp.path() / "out", options);
  EXPECT_FALSE(small.success);
  EXPECT_EQ(small.message.rfind("COLMAP could not reconstruct: its largest model has 2 images", 0),
            0u)
      << small.message;
  ExpectNothingLeft(tmp.path() / "out");
  fs::remove(small.log_file);
}

TEST(RunColmapMapper, CancelStopsASleepingColmapQuickly) {
  TempDir tmp("colmap-test");
  const fs::path images = MakeImages(tmp.path(), kNine);
  ColmapOptions options;
  options.program = WriteFake(tmp.path(), {"8", "", "feature_extractor"}).string();
  std::atomic<bool> cancel{false};
  options.progress = [&](const ColmapProgress&) { cancel = true; };  // cancel on the first line
  options.cancelled = [&] { return cancel.load(); };
  const fs::path out = tmp.path() / "out";
  const auto start = std::chrono::steady_clock::now();
  const ColmapReport r = RunColmapMapper(images, out, options);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_TRUE(r.cancelled);
  EXPECT_FALSE(r.success);
  EXPECT_LT(seconds, 10.0) << "the fake sleeps 30 s: it was not stopped";
  EXPECT_TRUE(r.log_file.empty());
  ExpectNothingLeft(out);
}

TEST(RunColmapMapper, ProgramLookedUpOnPath) {
  TempDir tmp("colmap-test");
  const fs::path bin = tmp.path() / "bin";
  fs::create_directories(bin);
  WriteFake(bin, {"8"}, "plumbline-fake-colmap");
  const std::string old_path = std::getenv("PATH") ? std::getenv("PATH") : "";
  setenv("PATH", (bin.string() + ":" + old_path).c_str(), 1);
  ColmapOptions options;
  options.program = "plumbline-fake-colmap";
  const ColmapReport r =
      RunColmapMapper(MakeImages(tmp.path(), kNine), tmp.path() / "out", options);
  setenv("PATH", old_path.c_str(), 1);
  ASSERT_TRUE(r.success) << r.message;
  EXPECT_EQ(r.models.size(), 1u);
  EXPECT_TRUE(fs::exists(bin / "calls.txt"));
}

TEST(RunColmapMapper, MissingProgramOrImagesAreClearErrors) {
  TempDir tmp("colmap-test");
  const fs::path images = MakeImages(tmp.path(), kNine);
  ColmapOptions options;
  options.program = "plumbline-no-such-colmap";
  ColmapReport r = RunColmapMapper(images, tmp.path() / "out", options);
  EXPECT_FALSE(r.success);
  EXPECT_EQ(r.message.rfind("plumbline-no-such-colmap: program not found on PATH (install "
                            "Debian's colmap package)",
                            0),
            0u)
      << r.message;
  ExpectNothingLeft(tmp.path() / "out");
  fs::remove(r.log_file);

  options.program = WriteFake(tmp.path(), {"8"}).string();
  fs::create_directories(tmp.path() / "empty");
  r = RunColmapMapper(tmp.path() / "empty", tmp.path() / "out", options);
  EXPECT_NE(r.message.find("empty: no images"), std::string::npos) << r.message;
  r = RunColmapMapper(tmp.path() / "missing", tmp.path() / "out", options);
  EXPECT_NE(r.message.find("missing: no such image folder"), std::string::npos) << r.message;
  fs::create_directories(tmp.path() / "taken");
  r = RunColmapMapper(images, tmp.path() / "taken", options);
  EXPECT_NE(r.message.find("taken: already exists"), std::string::npos) << r.message;
  options.matcher = "vocab_tree";
  r = RunColmapMapper(images, tmp.path() / "out", options);
  EXPECT_NE(r.message.find("matcher"), std::string::npos) << r.message;
  EXPECT_FALSE(fs::exists(tmp.path() / "calls.txt")) << "nothing may run before these checks";
}

// ---------------------------------------------------------------------------------------------
// The real colmap on synthetic photos of a flat, randomly textured wall.

bool OnPath(const std::string& program) {
  std::stringstream path(std::getenv("PATH") ? std::getenv("PATH") : "");
  for (std::string dir; std::getline(path, dir, ':');)
    if (!dir.empty() && ::access((fs::path(dir) / program).c_str(), X_OK) == 0) return true;
  return false;
}

// Ground truth of the synthetic photos: camera centres and focal length.
struct PlaneShots {
  std::vector<Eigen::Vector3d> centres;  // world frame: wall z = 0, cameras at z = -2 m
  double focal_px = 0;
};

// Renders n 640x480 photos of a 4 m x 4 m wall of coloured discs (world plane z = 0) from cameras
// 2 m in front of it spread over 2 m sideways, each turned towards the middle of the wall. The
// image of the plane is the homography K [r1 r2 t] S (S: texture pixel -> wall metres).
PlaneShots RenderPlaneShots(const fs::path& dir, int n) {
  cv::RNG rng(7);
  const int side = 2048;
  const double metres = 4.0, m_per_px = metres / side;
  cv::Mat texture(side, side, CV_8UC3, cv::Scalar(128, 128, 128));
  for (int i = 0; i < 6000; ++i)
    cv::circle(texture, {rng.uniform(0, side), rng.uniform(0, side)}, rng.uniform(3, 25),
               cv::Scalar(rng.uniform(0, 256), rng.uniform(0, 256), rng.uniform(0, 256)),
               cv::FILLED, cv::LINE_AA);
  cv::Mat noise(side, side, CV_8UC3);
  rng.fill(noise, cv::RNG::NORMAL, 0, 12);
  texture += noise;
  PlaneShots shots;
  shots.focal_px = 768;  // what COLMAP assumes without EXIF (1.2 x the longest side)
  const cv::Matx33d K(shots.focal_px, 0, 320, 0, shots.focal_px, 240, 0, 0, 1);
  const cv::Matx33d S(m_per_px, 0, -metres / 2, 0, m_per_px, -metres / 2, 0, 0, 1);
  for (int k = 0; k < n; ++k) {
    const double a = -1.0 + 2.0 * k / (n - 1);
    const cv::Vec3d centre(a, 0.15 * std::sin(3.0 * a), -2.0), target(0.3 * a, 0, 0);
    const cv::Vec3d z = cv::normalize(target - centre);
    const cv::Vec3d x = cv::normalize(cv::Vec3d(0, 1, 0).cross(z));
    const cv::Vec3d y = z.cross(x);
    const cv::Matx33d R(x[0], x[1], x[2], y[0], y[1], y[2], z[0], z[1], z[2]);  // cam_from_world
    const cv::Vec3d t = -(R * centre);
    const cv::Matx33d plane(R(0, 0), R(0, 1), t[0], R(1, 0), R(1, 1), t[1], R(2, 0), R(2, 1), t[2]);
    cv::Mat image;
    cv::warpPerspective(texture, image, cv::Mat(K * plane * S), cv::Size(640, 480),
                        cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(40, 40, 40));
    char name[32];
    std::snprintf(name, sizeof name, "shot_%02d.jpg", k);
    cv::imwrite((dir / name).string(), image);
    shots.centres.emplace_back(centre[0], centre[1], centre[2]);
  }
  return shots;
}

TEST(RunColmapMapper, RealColmapMapsSyntheticPhotos) {
  ASSERT_TRUE(OnPath("colmap"))
      << "colmap is not installed: run scripts/install-deps.sh (it installs Debian's colmap "
         "package)";
  TempDir tmp("colmap-test");
  const fs::path images = tmp.path() / "photos";
  fs::create_directories(images);
  const PlaneShots truth = RenderPlaneShots(images, 8);
  ColmapOptions options;
  options.max_num_features = 1024;
  options.threads = 2;
  const ColmapReport r = RunColmapMapper(images, tmp.path() / "out", options);
  ASSERT_TRUE(r.success) << r.message;
  ASSERT_FALSE(r.models.empty());
  const ColmapModel& model = r.models[0];
  EXPECT_GE(model.images.size(), 6u);
  EXPECT_GT(model.points, 300u);

  auto map = ReadColmapText(model.folder);
  ASSERT_TRUE(map.ok()) << map.error().message;
  ASSERT_EQ(map->keyframes.size(), model.images.size());
  ASSERT_EQ(map->cameras.size(), 1u);  // single_camera
  EXPECT_NEAR(map->cameras[0].fx, truth.focal_px, 0.02 * truth.focal_px);

  // Camera centres agree with the truth up to COLMAP's arbitrary similarity: every distance
  // between two centres, divided by the largest one, within 0.01 (measured: 0.001). The focal
  // length self-calibrates to 764.6 px for 768.
  std::vector<Eigen::Vector3d> got, want;
  for (const Keyframe& k : map->keyframes) {
    got.push_back(k.cam_from_world.Center());
    want.push_back(truth.centres.at(std::stoi(k.image.substr(5, 2))));
  }
  double got_max = 0, want_max = 0;
  for (std::size_t i = 0; i < got.size(); ++i)
    for (std::size_t j = 0; j < i; ++j) {
      got_max = std::max(got_max, (got[i] - got[j]).norm());
      want_max = std::max(want_max, (want[i] - want[j]).norm());
    }
  for (std::size_t i = 0; i < got.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      EXPECT_NEAR((got[i] - got[j]).norm() / got_max, (want[i] - want[j]).norm() / want_max, 0.01)
          << map->keyframes[i].image << " - " << map->keyframes[j].image;
}

}  // namespace
}  // namespace plumbline
