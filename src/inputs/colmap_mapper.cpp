// RunColmapMapper: the COLMAP pipeline as named stages (list images -> extract -> match -> map ->
// pick and convert models -> index), run in a hidden work folder that becomes out_dir at the end.
#include "plumbline/inputs/colmap_mapper.hpp"

#include <cctype>

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdint>
#include <deque>
#include <fstream>
#include <nlohmann/json.hpp>
#include <set>
#include <sstream>

#include "plumbline/inputs/subprocess.hpp"
#include "plumbline/util/files.hpp"
#include "staging_folder.hpp"

namespace plumbline {
namespace {

namespace fs = std::filesystem;

// Camera models COLMAP 3.8 knows (src/base/camera_models.h).
constexpr const char* kCameraModels[] = {"SIMPLE_PINHOLE",
                                         "PINHOLE",
                                         "SIMPLE_RADIAL",
                                         "RADIAL",
                                         "OPENCV",
                                         "OPENCV_FISHEYE",
                                         "FULL_OPENCV",
                                         "FOV",
                                         "SIMPLE_RADIAL_FISHEYE",
                                         "RADIAL_FISHEYE",
                                         "THIN_PRISM_FISHEYE"};
constexpr std::size_t kTailLines = 4;  // output lines quoted in a failure message

bool IsImageName(const fs::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".jpg" || ext == ".jpeg" || ext == ".png" || ext == ".tif" || ext == ".tiff";
}

Result<std::vector<std::string>> ListImages(const fs::path& images_dir) {
  std::error_code ec;
  if (!fs::is_directory(images_dir, ec))
    return Error{images_dir.string() + ": no such image folder"};
  std::vector<std::string> names;
  for (const fs::directory_entry& e : fs::directory_iterator(images_dir, ec))
    if (e.is_regular_file(ec) && IsImageName(e.path()))
      names.push_back(e.path().filename().string());
  if (ec) return Error{images_dir.string() + ": cannot list the folder: " + ec.message()};
  std::sort(names.begin(), names.end());
  if (names.empty())
    return Error{images_dir.string() + ": no images (jpg, jpeg, png, tif, tiff) in the folder"};
  return names;
}

// What every step shares: options, where COLMAP works, the report being filled.
struct Run {
  const ColmapOptions& options;
  fs::path work;
  ColmapReport& report;
  fs::path log() const { return work / "colmap.log"; }
};

std::string Threads(int threads) { return std::to_string(threads == 0 ? -1 : threads); }

std::string Quoted(const std::deque<std::string>& tail) {
  std::string s;
  for (const std::string& line : tail) s += (s.empty() ? "\"" : " / \"") + line + "\"";
  return s.empty() ? "(no output)" : s;
}

// Runs `colmap <command> args...`; progress lines go to options.progress, everything to the log.
// The Error names the step and quotes COLMAP's last lines; cancellation sets report.cancelled.
Status RunStep(Run& run, const std::string& stage, const std::string& what,
               const std::string& command, const std::vector<std::string>& args) {
  SubprocessOptions sub;
  sub.argv = {run.options.program, command};
  sub.argv.insert(sub.argv.end(), args.begin(), args.end());
  // glog's files go into the run's folder, not /tmp (where every COLMAP step would leave two).
  sub.env = {{"QT_QPA_PLATFORM", "offscreen"}, {"GLOG_log_dir", fs::absolute(run.work).string()}};
  sub.working_dir = run.work;
  sub.log_file = run.log();
  sub.cancelled = run.options.cancelled;
  std::deque<std::string> tail, warnings;  // last lines; last WARNING/ERROR lines
  bool no_model = false;
  sub.on_line = [&](const std::string& line) {
    if (line.find_first_not_of(" \t=-") == std::string::npos) return;  // blank or a rule
    tail.push_back(line);
    if (tail.size() > kTailLines) tail.pop_front();
    if (line.find("failed to create sparse model") != std::string::npos) {
      no_model = true;  // mapper's last word when no model has any image
    } else if (line.rfind("WARNING", 0) == 0 || line.rfind("ERROR", 0) == 0) {
      warnings.push_back(line);
      if (warnings.size() > kTailLines) warnings.pop_front();
    }
    if (!run.options.progress) return;
    if (auto p = ParseColmapProgress(stage, line)) {
      if (p->total == 0) p->total = run.report.images_in_folder;
      run.options.progress(*p);
    }
  };
  {
    std::ofstream log(run.log(), std::ios::app);
    log << "\n$ " << run.options.program << ' ' << command;
    for (const std::string& a : args) log << ' ' << a;
    log << '\n';
  }
  const auto start = std::chrono::steady_clock::now();
  const SubprocessResult r = RunSubprocess(sub);
  run.report.stage_seconds[stage] +=
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();

  if (!r.started) {
    if (r.not_found) return Error{r.message + " (install Debian's colmap package)"};
    return Error{r.message};
  }
  if (r.cancelled) {
    run.report.cancelled = true;
    return Error{"cancelled during " + what};
  }
  if (no_model)
    return Error{
        "COLMAP could not reconstruct: it found no two of the " +
        std::to_string(run.report.images_in_folder) +
        " images to start a model from (COLMAP: " + Quoted(warnings.empty() ? tail : warnings) +
        "); photos need overlap and texture, and the exhaustive matcher finds more pairs"};
  if (r.signal != 0)
    return Error{"COLMAP " + what + " (colmap " + command + ") was killed by signal " +
                 std::to_string(r.signal) + "; last output: " + Quoted(tail)};
  if (r.exit_code != 0)
    return Error{"COLMAP " + what + " (colmap " + command + ") failed with exit code " +
                 std::to_string(r.exit_code) + "; last output: " + Quoted(tail)};
  return Ok{};
}

// The number of registered images in a binary model: images.bin starts with a u64 count
// (shared/FORMATS.md). -1 when the file is missing or short.
long long RegisteredImages(const fs::path& sparse_model) {
  std::ifstream in(sparse_model / "images.bin", std::ios::binary);
  std::uint64_t count = 0;
  if (!in.read(reinterpret_cast<char*>(&count), sizeof count)) return -1;
  return static_cast<long long>(count);
}

// Image names and point count of a text model (shared/FORMATS.md). images.txt has two lines per
// image: "IMAGE_ID QW QX QY QZ TX TY TZ CAMERA_ID NAME" (NAME may hold spaces) and the POINTS2D
// line, which is blank for an image without points. points3D.txt has one line per point.
// Read here rather than with ReadColmapText because plumbline's camera has no fisheye models,
// which COLMAP may be asked for.
Result<ColmapModel> ReadTextModel(const fs::path& folder) {
  ColmapModel model;
  model.folder = folder;
  const fs::path images_txt = folder / "images.txt";
  std::ifstream images(images_txt);
  if (!images) return Error{images_txt.string() + ": missing (model_converter wrote no model)"};
  std::string line;
  while (std::getline(images, line)) {
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string field;
    for (int i = 0; i < 9; ++i) fields >> field;
    std::string name;
    std::getline(fields >> std::ws, name);
    while (!name.empty() && (name.back() == ' ' || name.back() == '\t')) name.pop_back();
    if (name.empty())
      return Error{images_txt.string() + ": malformed image line (expected 10 fields): " + line};
    model.images.push_back(name);
    std::getline(images, line);  // POINTS2D, possibly blank
  }
  std::ifstream points(folder / "points3D.txt");
  while (std::getline(points, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos && line[0] != '#') ++model.points;
  std::sort(model.images.begin(), model.images.end());
  return model;
}

// Drops small models, converts the rest to text and reads them back, most images first.
Status PickAndConvertModels(Run& run) {
  std::vector<std::pair<long long, int>> found;  // (registered images, k of sparse/k)
  std::error_code ec;
  for (const fs::directory_entry& e : fs::directory_iterator(run.work / "sparse", ec)) {
    const std::string name = e.path().filename().string();
    if (!e.is_directory() || name.empty() || name.size() > 6 ||
        name.find_first_not_of("0123456789") != std::string::npos)
      continue;  // not one of the mapper's numbered models
    found.emplace_back(RegisteredImages(e.path()), std::stoi(name));
  }
  std::sort(found.begin(), found.end(), [](auto& a, auto& b) {
    return a.first != b.first ? a.first > b.first : a.second < b.second;
  });
  if (found.empty() || found.front().first <= 0)
    return Error{"COLMAP could not reconstruct: the mapper registered none of the " +
                 std::to_string(run.report.images_in_folder) + " images"};
  const int min_images = run.options.min_model_images;
  std::vector<int> kept;
  for (const auto& [images, k] : found) {
    if (images >= min_images) {
      kept.push_back(k);
    } else if (images < 0) {
      run.report.dropped_models.push_back("sparse/" + std::to_string(k) + ": no images.bin");
    } else {
      run.report.dropped_models.push_back("sparse/" + std::to_string(k) + ": " +
                                          std::to_string(images) + " images (fewer than " +
                                          std::to_string(min_images) + ")");
    }
  }
  if (kept.empty())
    return Error{"COLMAP could not reconstruct: its largest model has " +
                 std::to_string(found.front().first) + " images (fewer than " +
                 std::to_string(min_images) + ")"};
  for (std::size_t i = 0; i < kept.size(); ++i) {
    const std::string k = std::to_string(kept[i]);
    fs::create_directories(run.work / "models" / k, ec);
    if (auto s = RunStep(run, "convert", "model conversion", "model_converter",
                         {"--input_path", "sparse/" + k, "--output_path", "models/" + k,
                          "--output_type", "TXT"});
        !s)
      return s;
    auto model = ReadTextModel(run.work / "models" / k);
    if (!model) return model.error();
    run.report.models.push_back(std::move(*model));
    if (run.options.progress)
      run.options.progress({"convert", static_cast<int>(i + 1), static_cast<int>(kept.size()), ""});
  }
  return Ok{};
}

Status WriteIndex(Run& run, const std::vector<std::string>& images) {
  std::set<std::string> registered;
  nlohmann::json models = nlohmann::json::array();
  for (const ColmapModel& m : run.report.models) {
    registered.insert(m.images.begin(), m.images.end());
    models.push_back({{"folder", "models/" + m.folder.filename().string()},
                      {"images", m.images},
                      {"points", m.points}});
  }
  for (const std::string& name : images)
    if (!registered.count(name)) run.report.images_left_out.push_back(name);
  const nlohmann::json index = {{"format", "plumbline-colmap-maps"},
                                {"models", models},
                                {"images_left_out", run.report.images_left_out},
                                {"dropped_models", run.report.dropped_models}};
  return WriteFileAtomic(run.work / "map.json", index.dump(2) + "\n");
}

// The steps that need COLMAP, in order; each returns the Error that ends the run.
Status RunPipeline(Run& run, const fs::path& images_dir, const std::vector<std::string>& images) {
  const ColmapOptions& o = run.options;
  {
    std::ofstream list(run.work / "image_list.txt");
    for (const std::string& name : images) list << name << '\n';
    if (!list) return Error{(run.work / "image_list.txt").string() + ": cannot write"};
  }
  std::vector<std::string> extract = {"--database_path",
                                      "database.db",
                                      "--image_path",
                                      images_dir.string(),
                                      "--image_list_path",
                                      "image_list.txt",
                                      "--ImageReader.single_camera",
                                      o.single_camera ? "1" : "0",
                                      "--ImageReader.camera_model",
                                      o.camera_model,
                                      "--SiftExtraction.use_gpu",
                                      "0",
                                      "--SiftExtraction.num_threads",
                                      Threads(o.threads),
                                      "--SiftExtraction.max_num_features",
                                      std::to_string(o.max_num_features)};
  if (!o.camera_params.empty()) {
    extract.push_back("--ImageReader.camera_params");
    extract.push_back(o.camera_params);
  }
  if (o.max_image_size > 0) {
    extract.push_back("--SiftExtraction.max_image_size");
    extract.push_back(std::to_string(o.max_image_size));
  }
  if (auto s = RunStep(run, "extract", "feature extraction", "feature_extractor", extract); !s)
    return s;
  std::error_code ec;
  fs::remove(run.work / "image_list.txt", ec);  // only COLMAP's input, not part of out_dir

  if (auto s = RunStep(run, "match", "feature matching", o.matcher + "_matcher",
                       {"--database_path", "database.db", "--SiftMatching.use_gpu", "0",
                        "--SiftMatching.num_threads", Threads(o.threads)});
      !s)
    return s;
  fs::create_directories(run.work / "sparse", ec);  // mapper wants its output folder to exist
  std::vector<std::string> mapper = {"--database_path",      "database.db",     "--image_path",
                                     images_dir.string(),    "--output_path",   "sparse",
                                     "--Mapper.num_threads", Threads(o.threads)};
  if (!o.refine_intrinsics)
    for (const char* flag :
         {"--Mapper.ba_refine_focal_length", "--Mapper.ba_refine_principal_point",
          "--Mapper.ba_refine_extra_params"})
      mapper.insert(mapper.end(), {flag, "0"});
  if (auto s = RunStep(run, "map", "mapping", "mapper", mapper); !s) return s;
  if (auto s = PickAndConvertModels(run); !s) return s;
  return WriteIndex(run, images);
}

// Keeps the log of a failed run where the user can read it once the work folder is gone.
fs::path KeepFailedLog(const fs::path& log, const fs::path& out_dir) {
  std::error_code ec;
  const fs::path kept =
      fs::temp_directory_path(ec) / ("plumbline-colmap-" + out_dir.filename().string() + "-" +
                                     std::to_string(::getpid()) + ".log");
  if (ec || !fs::copy_file(log, kept, fs::copy_options::overwrite_existing, ec)) return {};
  return kept;
}

}  // namespace

Status ColmapOptions::Check() const {
  if (program.empty()) return Error{"COLMAP options: program is empty"};
  if (matcher != "sequential" && matcher != "exhaustive")
    return Error{"COLMAP options: matcher '" + matcher + "' is not 'sequential' or 'exhaustive'"};
  if (std::find(std::begin(kCameraModels), std::end(kCameraModels), camera_model) ==
      std::end(kCameraModels))
    return Error{"COLMAP options: camera_model '" + camera_model +
                 "' is not a COLMAP camera model (SIMPLE_PINHOLE, PINHOLE, SIMPLE_RADIAL, RADIAL, "
                 "OPENCV, FULL_OPENCV, ...)"};
  if (!camera_params.empty()) {
    std::size_t numbers = 1;
    for (char c : camera_params) {
      if (c == ',')
        ++numbers;
      else if (!std::isdigit(static_cast<unsigned char>(c)) && c != '.' && c != '-' && c != '+' &&
               c != 'e' && c != 'E')
        return Error{"COLMAP options: camera_params '" + camera_params +
                     "' must be numbers separated by commas"};
    }
    if (numbers < 3) return Error{"COLMAP options: camera_params needs at least f, cx, cy"};
  }
  if (!refine_intrinsics && camera_params.empty())
    return Error{"COLMAP options: fixed intrinsics (refine_intrinsics off) need camera_params"};
  if (threads < 0) return Error{"COLMAP options: threads must be >= 0 (0 = all cores)"};
  if (max_num_features < 1) return Error{"COLMAP options: max_num_features must be >= 1"};
  if (max_image_size < 0) return Error{"COLMAP options: max_image_size must be >= 0 (0 = default)"};
  if (min_model_images < 1) return Error{"COLMAP options: min_model_images must be >= 1"};
  return Ok{};
}

ColmapReport RunColmapMapper(const fs::path& images_dir, const fs::path& out_dir_in,
                             const ColmapOptions& options) {
  ColmapReport report;
  auto fail = [&](const Error& e) {
    report.message = e.message;
    return report;
  };
  if (auto s = options.Check(); !s) return fail(s.error());
  std::error_code ec;
  const fs::path out_dir = NormalOutDir(out_dir_in);
  if (fs::exists(out_dir, ec))
    return fail({out_dir.string() + ": already exists; choose a new folder or remove it first"});
  const fs::path images_abs = fs::absolute(images_dir, ec).lexically_normal();
  auto images = ListImages(images_abs);
  if (!images) return fail(images.error());
  report.images_in_folder = static_cast<int>(images->size());

  ColmapOptions resolved = options;
  // COLMAP runs in the work folder, so a relative program path has to be made absolute.
  if (resolved.program.find('/') != std::string::npos)
    resolved.program = fs::absolute(resolved.program, ec).string();
  StagingFolder work(out_dir);
  if (auto s = work.Create(); !s) return fail(s.error());
  Run run{resolved, work.path(), report};

  Status status = RunPipeline(run, images_abs, *images);
  if (status) status = work.Commit();
  if (!status) {
    report.models.clear();
    report.images_left_out.clear();
    if (report.cancelled) {
      report.message = "cancelled";
      return report;
    }
    report.log_file = KeepFailedLog(run.log(), out_dir);
    report.message = status.error().message;
    if (!report.log_file.empty())
      report.message += ". Full COLMAP output: " + report.log_file.string();
    return report;
  }
  for (ColmapModel& m : report.models) m.folder = out_dir / "models" / m.folder.filename();
  report.log_file = out_dir / "colmap.log";
  report.success = true;
  return report;
}

}  // namespace plumbline
