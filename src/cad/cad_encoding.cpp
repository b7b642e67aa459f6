// The binary form of a loaded model (or of the error loading it): the isolated reader's answer
// through its pipe, and the model cache's file. Fixed-size values in this machine's byte order;
// every read is bounds-checked, so a short or damaged answer is an error, never a crash.
#include "cad_encoding.hpp"

#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

namespace plumbline {

namespace {

constexpr std::uint32_t kMagic = 0x504c4341;  // "PLCA"

class Writer {
 public:
  template <typename T>
  void Put(const T& value) {
    bytes_.append(reinterpret_cast<const char*>(&value), sizeof(T));
  }
  void PutString(const std::string& s) {
    Put<std::uint64_t>(s.size());
    bytes_ += s;
  }
  template <typename T>
  void PutArray(const std::vector<T>& values) {
    Put<std::uint64_t>(values.size());
    bytes_.append(reinterpret_cast<const char*>(values.data()), values.size() * sizeof(T));
  }
  const std::string& bytes() const { return bytes_; }

 private:
  std::string bytes_;
};

// Reads what Writer wrote; any read past the end makes ok() false (a child that died midway).
class Reader {
 public:
  explicit Reader(std::string_view bytes) : bytes_(bytes) {}
  template <typename T>
  T Get() {
    T value{};
    if (!Take(sizeof(T))) return value;
    std::memcpy(static_cast<void*>(&value), bytes_.data() + at_ - sizeof(T), sizeof(T));
    return value;
  }
  std::string GetString() {
    const auto n = Get<std::uint64_t>();
    if (!Take(n)) return {};
    return std::string(bytes_.substr(at_ - n, n));
  }
  template <typename T>
  std::vector<T> GetArray() {
    const auto n = Get<std::uint64_t>();
    if (n > bytes_.size() / sizeof(T) || !Take(n * sizeof(T))) {
      ok_ = false;
      return {};
    }
    std::vector<T> values(n);
    std::memcpy(static_cast<void*>(values.data()), bytes_.data() + at_ - n * sizeof(T),
                n * sizeof(T));
    return values;
  }
  bool failed() const { return !ok_; }
  bool done() const { return ok_ && at_ == bytes_.size(); }  // all read, nothing left over

 private:
  bool Take(std::uint64_t n) {
    if (!ok_ || n > bytes_.size() - at_) return ok_ = false;
    at_ += n;
    return true;
  }
  std::string_view bytes_;
  std::size_t at_ = 0;
  bool ok_ = true;
};

}  // namespace

std::string EncodeCadResult(const Result<CadModel>& result) {
  Writer w;
  w.Put(kMagic);
  w.Put<std::uint8_t>(result.ok());
  if (!result.ok()) {
    w.PutString(result.error().message);
    return w.bytes();
  }
  const CadModel& m = *result;
  w.PutString(m.source);
  w.Put<std::uint64_t>(m.materials.size());
  for (const std::string& name : m.materials) w.PutString(name);
  w.Put(m.up_axis);
  w.PutString(m.up_axis_source);
  w.Put(m.metres_per_unit);
  w.Put<std::uint64_t>(m.elements.size());
  for (const CadElement& e : m.elements) {
    w.PutString(e.name);
    w.PutString(e.type);
    w.PutString(e.guid);
    w.PutArray(e.vertices);
    w.PutArray(e.triangles);
    w.PutArray(e.triangle_material);
    w.Put(e.bbox.min());
    w.Put(e.bbox.max());
  }
  return w.bytes();
}

Result<CadModel> DecodeCadResult(std::string_view bytes, const std::string& file) {
  Reader r(bytes);
  const Error broken{file + ": cannot load model: the model reader's answer was cut short"};
  if (r.Get<std::uint32_t>() != kMagic) return broken;
  if (!r.Get<std::uint8_t>()) {
    std::string message = r.GetString();
    if (!r.done()) return broken;
    return Error{message};
  }
  CadModel m;
  m.source = r.GetString();
  const auto materials = r.Get<std::uint64_t>();
  for (std::uint64_t i = 0; i < materials && !r.failed(); ++i) {
    m.materials.push_back(r.GetString());
  }
  m.up_axis = r.Get<Eigen::Vector3d>();
  m.up_axis_source = r.GetString();
  m.metres_per_unit = r.Get<double>();
  const auto elements = r.Get<std::uint64_t>();
  if (r.failed() || elements > bytes.size()) return broken;
  m.elements.resize(elements);
  for (CadElement& e : m.elements) {
    e.name = r.GetString();
    e.type = r.GetString();
    e.guid = r.GetString();
    e.vertices = r.GetArray<Eigen::Vector3d>();
    e.triangles = r.GetArray<Eigen::Vector3i>();
    e.triangle_material = r.GetArray<int>();
    const auto lo = r.Get<Eigen::Vector3d>();
    const auto hi = r.Get<Eigen::Vector3d>();
    e.bbox = Eigen::AlignedBox3d(lo, hi);
  }
  if (!r.done()) return broken;
  return m;
}

}  // namespace plumbline
