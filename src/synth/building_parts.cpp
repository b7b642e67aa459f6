// Small geometry helpers shared by the procedural and the model-based building.
#include <map>
#include <tuple>

#include "plumbline/synth/building.hpp"

namespace plumbline {

const std::vector<std::string>& SynthMaterialNames() {
  static const std::vector<std::string> names = {"brick", "concrete", "frame", "glass", "ground"};
  return names;
}

namespace synth_detail {

void AddQuad(CadElement& e, const Eigen::Vector3d& a, const Eigen::Vector3d& b,
             const Eigen::Vector3d& c, const Eigen::Vector3d& d, SynthMaterial m) {
  const int base = static_cast<int>(e.vertices.size());
  e.vertices.insert(e.vertices.end(), {a, b, c, d});
  e.triangles.emplace_back(base, base + 1, base + 2);
  e.triangles.emplace_back(base, base + 2, base + 3);
  e.triangle_material.push_back(static_cast<int>(m));
  e.triangle_material.push_back(static_cast<int>(m));
}

void Finish(CadElement& e) {
  if (!ParseIfcNodeName(e.name, &e.type, &e.guid)) e.type.clear(), e.guid.clear();
  std::map<std::tuple<double, double, double>, int> index;
  std::vector<Eigen::Vector3d> unique;
  std::vector<int> remap(e.vertices.size());
  for (size_t i = 0; i < e.vertices.size(); ++i) {
    const auto& v = e.vertices[i];
    const auto key = std::make_tuple(v.x(), v.y(), v.z());
    auto [it, inserted] = index.emplace(key, static_cast<int>(unique.size()));
    if (inserted) unique.push_back(v);
    remap[i] = it->second;
  }
  for (auto& t : e.triangles) t = Eigen::Vector3i(remap[t[0]], remap[t[1]], remap[t[2]]);
  e.vertices = std::move(unique);
  e.bbox.setEmpty();
  for (const auto& v : e.vertices) e.bbox.extend(v);
}

CadElement MakeGround(double cx, double cz, double y, double half_m) {
  CadElement g;
  g.name = "Ground";
  const Eigen::Vector3d a(cx - half_m, y, cz + half_m), b(cx + half_m, y, cz + half_m),
      c(cx + half_m, y, cz - half_m), d(cx - half_m, y, cz - half_m);
  AddQuad(g, a, b, c, d, SynthMaterial::kGround);
  Finish(g);
  return g;
}

std::vector<Facade> MakeFacades(double x0, double x1, double z0, double z1, double y0,
                                double height) {
  // "right" is as seen from outside: right = -normal x up.
  const double lx = x1 - x0, lz = z1 - z0;
  return {{"south", {x0, y0, z1}, {1, 0, 0}, {0, 0, 1}, lx, height},
          {"east", {x1, y0, z1}, {0, 0, -1}, {1, 0, 0}, lz, height},
          {"north", {x1, y0, z0}, {-1, 0, 0}, {0, 0, -1}, lx, height},
          {"west", {x0, y0, z0}, {0, 0, 1}, {-1, 0, 0}, lz, height}};
}

std::string MakeGlobalId(std::uint64_t seed, const std::string& label) {
  static const char* kAlphabet = "0123456789ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz_$";
  // FNV-1a over the label, then splitmix64 steps: stable across platforms and runs.
  std::uint64_t h = 1469598103934665603ull ^ seed;
  for (unsigned char ch : label) h = (h ^ ch) * 1099511628211ull;
  auto next = [&h]() {
    h += 0x9E3779B97F4A7C15ull;
    std::uint64_t z = h;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  };
  std::string id(22, '0');
  std::uint64_t bits = next();
  for (int i = 0; i < 22; ++i) {
    if (i == 11) bits = next();
    id[i] = kAlphabet[bits & 63];
    bits >>= 6;
  }
  id[0] = kAlphabet[next() & 3];  // a real GlobalId encodes 128 bits: first character is 0-3
  return id;
}

}  // namespace synth_detail
}  // namespace plumbline

namespace plumbline {

void RemapToSynthMaterials(CadModel& model) {
  const auto& names = SynthMaterialNames();
  std::vector<int> remap(model.materials.size(), static_cast<int>(SynthMaterial::kConcrete));
  for (size_t i = 0; i < model.materials.size(); ++i)
    for (size_t k = 0; k < names.size(); ++k)
      if (model.materials[i] == names[k]) remap[i] = static_cast<int>(k);
  for (CadElement& e : model.elements)
    for (int& m : e.triangle_material)
      m = m >= 0 && m < static_cast<int>(remap.size()) ? remap[m]
                                                       : static_cast<int>(SynthMaterial::kConcrete);
  model.materials = names;
}

}  // namespace plumbline
