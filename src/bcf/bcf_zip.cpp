// The .bcfzip container: libzip writes and reads it; a folder with the same layout reads too.
#include <unistd.h>
#include <fstream>
#include <map>

#include <zip.h>
#include <pugixml.hpp>

#include "bcf_parse.hpp"
#include "plumbline/bcf/bcf.hpp"
#include "plumbline/bcf/ifc_guid.hpp"

namespace plumbline {
namespace fs = std::filesystem;
namespace {

using bcf_detail::Files;

// An archive's entries larger than this are refused rather than read (a damaged or hostile file
// may claim any size); a snapshot is a few MB.
constexpr zip_uint64_t kMaxEntryBytes = 256ull << 20;

Status CheckTopic(const BcfTopic& t, BcfVersion version) {
  const std::string where = "topic '" + t.title + "'";
  if (!ParseUuid(t.guid)) return Error{where + ": its GUID '" + t.guid + "' is not a UUID"};
  if (t.title.empty()) return Error{"topic " + t.guid + " has no title"};
  if (t.creation_date.empty() || t.creation_author.empty())
    return Error{where + ": CreationDate and CreationAuthor are required"};
  for (const BcfViewpoint& v : t.viewpoints) {
    if (!ParseUuid(v.guid)) return Error{where + ": viewpoint GUID '" + v.guid + "' is not a UUID"};
    for (const std::string& g : v.selection)
      if (!IsIfcGlobalId(g)) return Error{where + ": '" + g + "' is not an IFC GlobalId"};
    if (!v.camera) continue;
    const double fov = v.camera->field_of_view_deg;
    if (version == BcfVersion::k2_1 && !(fov >= 45 && fov <= 60))
      return Error{where + ": BCF 2.1 allows a field of view of 45-60 degrees only, not " +
                   std::to_string(fov)};
    if (!(fov > 0 && fov < 180)) return Error{where + ": field of view " + std::to_string(fov)};
    if (version == BcfVersion::k3_0 && !(v.camera->aspect_ratio > 0))
      return Error{where + ": BCF 3.0 needs the camera's aspect ratio"};
  }
  return Ok{};
}

Files ArchiveFiles(const BcfArchive& archive) {
  Files files;
  files["bcf.version"] = VersionXml(archive.version);
  for (const BcfTopic& t : archive.topics) {
    files[t.guid + "/markup.bcf"] = MarkupXml(t, archive.version);
    for (const BcfViewpoint& v : t.viewpoints) {
      files[t.guid + "/" + v.file] = ViewpointXml(v, archive.version);
      if (!v.snapshot_file.empty() && !v.snapshot_png.empty())
        files[t.guid + "/" + v.snapshot_file] =
            std::string(v.snapshot_png.begin(), v.snapshot_png.end());
    }
  }
  return files;
}

Status WriteZip(const Files& files, const fs::path& path) {
  int code = 0;
  zip_t* zip = zip_open(path.c_str(), ZIP_CREATE | ZIP_TRUNCATE, &code);
  if (!zip) {
    zip_error_t error;
    zip_error_init_with_code(&error, code);
    const std::string message = zip_error_strerror(&error);
    zip_error_fini(&error);
    return Error{"cannot create " + path.string() + ": " + message};
  }
  for (const auto& [name, bytes] : files) {
    zip_source_t* source = zip_source_buffer(zip, bytes.data(), bytes.size(), 0);
    if (!source ||
        zip_file_add(zip, name.c_str(), source, ZIP_FL_OVERWRITE | ZIP_FL_ENC_UTF_8) < 0) {
      if (source) zip_source_free(source);
      const std::string message = zip_strerror(zip);
      zip_discard(zip);
      return Error{"writing " + name + " into " + path.string() + ": " + message};
    }
  }
  if (zip_close(zip) < 0) {
    const std::string message = zip_strerror(zip);
    zip_discard(zip);
    return Error{"writing " + path.string() + ": " + message};
  }
  return Ok{};
}

Result<Files> ReadZip(const fs::path& path) {
  int code = 0;
  zip_t* zip = zip_open(path.c_str(), ZIP_RDONLY, &code);
  if (!zip) {
    zip_error_t error;
    zip_error_init_with_code(&error, code);
    const std::string message = zip_error_strerror(&error);
    zip_error_fini(&error);
    return Error{path.string() + " is not a readable BCF zip: " + message};
  }
  Files files;
  const zip_int64_t n = zip_get_num_entries(zip, 0);
  for (zip_int64_t i = 0; i < n; ++i) {
    zip_stat_t st;
    if (zip_stat_index(zip, i, 0, &st) < 0 || !(st.valid & ZIP_STAT_SIZE)) continue;
    const std::string name = st.name ? st.name : "";
    if (name.empty() || name.back() == '/') continue;
    if (st.size > kMaxEntryBytes) {
      zip_close(zip);
      return Error{path.string() + ": entry " + name + " claims " + std::to_string(st.size) +
                   " bytes, more than a BCF file holds"};
    }
    std::string bytes(st.size, '\0');
    zip_file_t* f = zip_fopen_index(zip, i, 0);
    const zip_int64_t got = f ? zip_fread(f, bytes.data(), bytes.size()) : -1;
    if (f) zip_fclose(f);
    if (got != static_cast<zip_int64_t>(bytes.size())) {
      const std::string message = zip_strerror(zip);
      zip_close(zip);
      return Error{path.string() + ": cannot read entry " + name + " (" + message + ")"};
    }
    files[name] = std::move(bytes);
  }
  zip_close(zip);
  return files;
}

Result<Files> ReadFolder(const fs::path& dir) {
  Files files;
  std::error_code ec;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::end(it);
       it.increment(ec)) {
    if (!it->is_regular_file(ec) || it.depth() > 1) continue;
    std::ifstream in(it->path(), std::ios::binary);
    std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    files[fs::relative(it->path(), dir, ec).generic_string()] = std::move(bytes);
  }
  if (ec) return Error{"cannot read folder " + dir.string() + ": " + ec.message()};
  return files;
}

}  // namespace

Status WriteBcfZip(const BcfArchive& archive, const fs::path& path) {
  if (archive.topics.empty()) return Error{"no topics to write into " + path.string()};
  for (const BcfTopic& t : archive.topics)
    if (Status s = CheckTopic(t, archive.version); !s) return s;
  const Files files = ArchiveFiles(archive);
  const fs::path temporary =
      path.parent_path() / (path.filename().string() + ".writing-" + std::to_string(getpid()));
  if (Status s = WriteZip(files, temporary); !s) {
    std::error_code ec;
    fs::remove(temporary, ec);
    return s;
  }
  std::error_code ec;
  fs::rename(temporary, path, ec);
  if (ec) {
    fs::remove(temporary, ec);
    return Error{"cannot move the finished BCF into place at " + path.string() + ": " +
                 ec.message()};
  }
  return Ok{};
}

Result<std::map<std::string, std::string>> ReadBcfEntries(const fs::path& path) {
  std::error_code ec;
  if (!fs::exists(path, ec)) return Error{"BCF file " + path.string() + " does not exist"};
  return fs::is_directory(path, ec) ? ReadFolder(path) : ReadZip(path);
}

Result<BcfArchive> ReadBcf(const fs::path& path) {
  Result<Files> files = ReadBcfEntries(path);
  if (!files) return files.error();
  return bcf_detail::ParseBcfFiles(*files, path.string());
}

}  // namespace plumbline
