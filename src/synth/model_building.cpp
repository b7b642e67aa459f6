// An existing CAD model (e.g. the Revit duplex) as the as-designed building. The as-built copy
// has every IfcWindow widened and perturbed about its own centre, in its own wall plane.
#include <Eigen/Eigenvalues>

#include "plumbline/cad/cad_io.hpp"
#include "plumbline/synth/building.hpp"

namespace plumbline {
namespace {

using Eigen::Vector3d;

bool Contains(const std::string& haystack, const char* needle) {
  std::string h = haystack;
  for (char& ch : h) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  return h.find(needle) != std::string::npos;
}

SynthMaterial MaterialFor(const std::string& type, const std::string& material_name) {
  if (type == "IfcWindow")
    // Note: in duplex.ifc as assimp 5.2 reads it, the "Sash" solid covers the pane (its opening is
    // not cut), so those windows render as frame colour.
    return Contains(material_name, "glass") || Contains(material_name, "glaz") ||
                   Contains(material_name, "pane")
               ? SynthMaterial::kGlass
               : SynthMaterial::kFrame;
  if (type == "IfcDoor" || type == "IfcRailing") return SynthMaterial::kFrame;
  if (type.rfind("IfcWall", 0) == 0) return SynthMaterial::kBrick;
  return SynthMaterial::kConcrete;
}

// A window's frame: centre, width axis (right as seen from outside), outward normal, extents.
struct WindowFrame {
  Vector3d centre, right, normal;
  double width = 0, height = 0, outer = 0;  // outer: offset of the outer face along normal
};

WindowFrame FitWindowFrame(const CadElement& e, const Vector3d& building_centre) {
  const Vector3d up = Vector3d::UnitY();
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  for (const auto& v : e.vertices) mean += Eigen::Vector2d(v.x(), v.z());
  mean /= static_cast<double>(e.vertices.size());
  Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
  for (const auto& v : e.vertices) {
    const Eigen::Vector2d d = Eigen::Vector2d(v.x(), v.z()) - mean;
    cov += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(cov);
  const Eigen::Vector2d major = eig.eigenvectors().col(1);  // along the wall
  WindowFrame f;
  f.normal = Vector3d(-major.y(), 0, major.x());
  const Vector3d to_outside = e.bbox.center() - building_centre;
  if (f.normal.dot(to_outside) < 0) f.normal = -f.normal;
  f.right = (-f.normal).cross(up).normalized();
  double s0 = 1e30, s1 = -1e30, y0 = 1e30, y1 = -1e30, n1 = -1e30;
  const Vector3d origin(mean.x(), 0, mean.y());
  for (const auto& v : e.vertices) {
    const Vector3d d = v - origin;
    s0 = std::min(s0, d.dot(f.right));
    s1 = std::max(s1, d.dot(f.right));
    y0 = std::min(y0, v.y());
    y1 = std::max(y1, v.y());
    n1 = std::max(n1, d.dot(f.normal));
  }
  f.centre = origin + 0.5 * (s0 + s1) * f.right + 0.5 * (y0 + y1) * up;
  f.width = s1 - s0;
  f.height = y1 - y0;
  f.outer = n1;
  return f;
}

std::array<Vector3d, 4> FrameCorners(const WindowFrame& f) {
  const Vector3d up = Vector3d::UnitY();
  const Vector3d c = f.centre + f.outer * f.normal;
  const Vector3d r = 0.5 * f.width * f.right, u = 0.5 * f.height * up;
  return {c - r + u, c + r + u, c + r - u, c - r - u};
}

}  // namespace

Result<SynthBuilding> BuildFromModel(const SiteConfig& c, std::mt19937_64& rng) {
  auto loaded = LoadCadModel(c.model);
  if (!loaded) return loaded.error();
  SynthBuilding b;
  b.design = std::move(*loaded);
  if (!b.design.up_axis.isApprox(Vector3d::UnitY()))
    return Error{c.model + ": the synthetic site needs a +Y-up model (this one is not)"};
  b.asbuilt = b.design;
  b.asbuilt.materials = SynthMaterialNames();
  const Eigen::AlignedBox3d box = b.design.Bounds();
  const Vector3d centre = box.center();
  std::normal_distribution<double> dev(0.0, 1.0);
  const Vector3d up = Vector3d::UnitY();

  for (size_t i = 0; i < b.asbuilt.elements.size(); ++i) {
    CadElement& e = b.asbuilt.elements[i];
    const CadElement& design = b.design.elements[i];
    e.triangle_material.resize(e.triangles.size());
    for (size_t t = 0; t < e.triangles.size(); ++t) {
      const int src = design.triangle_material.empty() ? -1 : design.triangle_material[t];
      const std::string src_name = src >= 0 && src < static_cast<int>(b.design.materials.size())
                                       ? b.design.materials[src]
                                       : "";
      e.triangle_material[t] = static_cast<int>(MaterialFor(e.type, src_name));
    }
    if (e.type != "IfcWindow" || e.vertices.size() < 4) continue;
    const WindowFrame f = FitWindowFrame(design, centre);
    const double w = f.width * (1.0 + c.model_window_widen_ratio) + c.window_deviation_m * dev(rng);
    const double h = f.height + c.window_deviation_m * dev(rng);
    const double kw = w / f.width, kh = h / f.height;
    for (Vector3d& v : e.vertices) {
      const Vector3d d = v - f.centre;
      v = f.centre + kw * d.dot(f.right) * f.right + kh * d.dot(up) * up +
          d.dot(f.normal) * f.normal;
    }
    synth_detail::Finish(e);
    WindowFrame fb = f;
    fb.width = w;
    fb.height = h;
    WindowTruth t;
    t.element = e.name;
    t.facade = "";
    t.design_corners = FrameCorners(f);
    t.asbuilt_corners = FrameCorners(fb);
    t.design_width_m = f.width;
    t.design_height_m = f.height;
    t.asbuilt_width_m = w;
    t.asbuilt_height_m = h;
    t.normal = f.normal;
    b.windows.push_back(t);
  }
  const double height = box.max().y() - box.min().y();
  b.facades = synth_detail::MakeFacades(box.min().x(), box.max().x(), box.min().z(), box.max().z(),
                                        box.min().y(), height);
  for (WindowTruth& t : b.windows) {  // name the facade the window faces most
    double best = -1;
    for (const Facade& f : b.facades)
      if (f.normal.dot(t.normal) > best) best = f.normal.dot(t.normal), t.facade = f.name;
  }
  b.asbuilt.elements.push_back(
      synth_detail::MakeGround(centre.x(), centre.z(), box.min().y(), 150.0));
  return b;
}

}  // namespace plumbline
