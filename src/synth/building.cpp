// The procedural building: a rectangular block of `storeys` storeys; each facade is one wall per
// storey with a window opening per bay, columns at every bay line standing proud of the walls,
// slab edges overhanging at each floor, windows with an outer frame flush with the wall face and
// the glass recessed behind it.
#include <algorithm>

#include "plumbline/synth/building.hpp"

namespace plumbline {
namespace {

using Eigen::Vector3d;
using synth_detail::AddQuad;
using synth_detail::Finish;

const Vector3d kUp = Vector3d::UnitY();

// Facade-local coordinates: s along `right`, y up, d depth into the building (d = 0 on the face).
struct Local {
  const Facade& f;
  Vector3d operator()(double s, double y, double d) const {
    return f.origin + s * f.right + y * kUp - d * f.normal;
  }
};

// An axis-aligned box in facade-local coordinates, faces wound outward.
void AddLocalBox(CadElement& e, const Local& L, double s0, double s1, double y0, double y1,
                 double d0, double d1, SynthMaterial m) {
  // Corner naming: p(s, y, d) with 0/1 for min/max.
  auto p = [&](int s, int y, int d) { return L(s ? s1 : s0, y ? y1 : y0, d ? d1 : d0); };
  AddQuad(e, p(0, 0, 0), p(1, 0, 0), p(1, 1, 0), p(0, 1, 0), m);  // front (faces outward)
  AddQuad(e, p(1, 0, 1), p(0, 0, 1), p(0, 1, 1), p(1, 1, 1), m);  // back
  AddQuad(e, p(0, 0, 1), p(0, 0, 0), p(0, 1, 0), p(0, 1, 1), m);  // left
  AddQuad(e, p(1, 0, 0), p(1, 0, 1), p(1, 1, 1), p(1, 1, 0), m);  // right
  AddQuad(e, p(0, 1, 0), p(1, 1, 0), p(1, 1, 1), p(0, 1, 1), m);  // top
  AddQuad(e, p(0, 0, 1), p(1, 0, 1), p(1, 0, 0), p(0, 0, 0), m);  // bottom
}

struct Opening {
  double s0, s1, y0, y1;
};

// A wall slab [0, length] x [y0, y1] x [0, thickness] with rectangular openings: both faces are
// split into a grid at the openings' edges and the cells outside openings are emitted; each
// opening gets its four reveal faces.
void AddWallWithOpenings(CadElement& e, const Local& L, double length, double y0, double y1,
                         double thickness, const std::vector<Opening>& openings) {
  std::vector<double> ss = {0, length}, ys = {y0, y1};
  for (const Opening& o : openings) {
    ss.insert(ss.end(), {o.s0, o.s1});
    ys.insert(ys.end(), {o.y0, o.y1});
  }
  std::sort(ss.begin(), ss.end());
  std::sort(ys.begin(), ys.end());
  ss.erase(std::unique(ss.begin(), ss.end()), ss.end());
  ys.erase(std::unique(ys.begin(), ys.end()), ys.end());
  const auto m = SynthMaterial::kBrick;
  for (size_t i = 0; i + 1 < ss.size(); ++i)
    for (size_t j = 0; j + 1 < ys.size(); ++j) {
      const double sc = 0.5 * (ss[i] + ss[i + 1]), yc = 0.5 * (ys[j] + ys[j + 1]);
      const bool in_opening = std::any_of(openings.begin(), openings.end(), [&](const Opening& o) {
        return sc > o.s0 && sc < o.s1 && yc > o.y0 && yc < o.y1;
      });
      if (in_opening) continue;
      AddQuad(e, L(ss[i], ys[j], 0), L(ss[i + 1], ys[j], 0), L(ss[i + 1], ys[j + 1], 0),
              L(ss[i], ys[j + 1], 0), m);
      AddQuad(e, L(ss[i + 1], ys[j], thickness), L(ss[i], ys[j], thickness),
              L(ss[i], ys[j + 1], thickness), L(ss[i + 1], ys[j + 1], thickness), m);
    }
  for (const Opening& o : openings) {  // reveals, facing into the opening
    AddQuad(e, L(o.s0, o.y0, thickness), L(o.s0, o.y0, 0), L(o.s0, o.y1, 0),
            L(o.s0, o.y1, thickness), m);
    AddQuad(e, L(o.s1, o.y0, 0), L(o.s1, o.y0, thickness), L(o.s1, o.y1, thickness),
            L(o.s1, o.y1, 0), m);
    AddQuad(e, L(o.s0, o.y1, 0), L(o.s1, o.y1, 0), L(o.s1, o.y1, thickness),
            L(o.s0, o.y1, thickness), m);
    AddQuad(e, L(o.s0, o.y0, thickness), L(o.s1, o.y0, thickness), L(o.s1, o.y0, 0),
            L(o.s0, o.y0, 0), m);
  }
  // Ends and top/bottom of the wall.
  AddQuad(e, L(0, y0, thickness), L(0, y0, 0), L(0, y1, 0), L(0, y1, thickness), m);
  AddQuad(e, L(length, y0, 0), L(length, y0, thickness), L(length, y1, thickness), L(length, y1, 0),
          m);
  AddQuad(e, L(0, y1, 0), L(length, y1, 0), L(length, y1, thickness), L(0, y1, thickness), m);
  AddQuad(e, L(0, y0, thickness), L(length, y0, thickness), L(length, y0, 0), L(0, y0, 0), m);
}

// Window: an outer frame of four bars flush with the wall face and the glass at the recess; a
// window built as far as its frame has no glass, an opening has neither.
void AddWindow(CadElement& e, const Local& L, const Opening& o, const SiteConfig& c,
               const std::string& state = "glazed") {
  if (state == "opening") return;
  const double fw = c.frame_width_m, depth = std::max(c.frame_depth_m, c.glass_recess_m);
  const auto fm = SynthMaterial::kFrame;
  AddLocalBox(e, L, o.s0, o.s0 + fw, o.y0, o.y1, 0, depth, fm);
  AddLocalBox(e, L, o.s1 - fw, o.s1, o.y0, o.y1, 0, depth, fm);
  AddLocalBox(e, L, o.s0 + fw, o.s1 - fw, o.y1 - fw, o.y1, 0, depth, fm);
  AddLocalBox(e, L, o.s0 + fw, o.s1 - fw, o.y0, o.y0 + fw, 0, depth, fm);
  if (state == "frame") return;
  const double g = c.glass_recess_m;
  AddQuad(e, L(o.s0 + fw, o.y0 + fw, g), L(o.s1 - fw, o.y0 + fw, g), L(o.s1 - fw, o.y1 - fw, g),
          L(o.s0 + fw, o.y1 - fw, g), SynthMaterial::kGlass);
}

std::array<Vector3d, 4> Corners(const Local& L, const Opening& o) {
  return {L(o.s0, o.y1, 0), L(o.s1, o.y1, 0), L(o.s1, o.y0, 0), L(o.s0, o.y0, 0)};
}

// An element's name: type, label and a GlobalId derived from the seed.
std::string ElementName(const SiteConfig& c, const std::string& type, const std::string& label) {
  return type + "_" + label + "_" + synth_detail::MakeGlobalId(c.seed, type + label);
}

void AddBoth(CadElement e_design, CadElement e_built, SynthBuilding* b) {
  Finish(e_design);
  Finish(e_built);
  b->design.elements.push_back(std::move(e_design));
  b->asbuilt.elements.push_back(std::move(e_built));
}

// The window of one bay as designed and as built (its opening od / ob), and its truth.
void AddWindowPair(const SiteConfig& c, const Facade& f, const std::string& label,
                   const Opening& od, const Opening& ob, SynthBuilding* b) {
  const Local L{f};
  CadElement wd, wb;
  wd.name = wb.name = ElementName(c, "IfcWindow", label);
  const auto state = c.window_states.find(label);
  const std::string& built =
      state == c.window_states.end() ? c.window_state_default : state->second;
  AddWindow(wd, L, od, c);
  AddWindow(wb, L, ob, c, built);
  WindowTruth t;
  t.element = wd.name;
  t.facade = f.name;
  t.design_corners = Corners(L, od);
  t.asbuilt_corners = Corners(L, ob);
  t.design_width_m = od.s1 - od.s0;
  t.design_height_m = od.y1 - od.y0;
  t.asbuilt_width_m = ob.s1 - ob.s0;
  t.asbuilt_height_m = ob.y1 - ob.y0;
  t.normal = f.normal;
  t.label = label;
  t.state = built;
  b->windows.push_back(t);
  AddBoth(std::move(wd), std::move(wb), b);
}

// One storey's wall of facade f with a window in each of its first `window_bays` bays (design and
// as built, the latter deviating by draws from dev).
void AddStorey(const SiteConfig& c, const Facade& f, const std::string& tag, int storey,
               int window_bays, std::normal_distribution<double>& dev, std::mt19937_64& rng,
               SynthBuilding* b) {
  const Local L{f};
  const double y0 = storey * c.storey_height_m;
  const double y1 = (storey + 1) * c.storey_height_m - c.slab_thickness_m;
  std::vector<Opening> design_openings, built_openings;
  for (int bay = 0; bay < window_bays; ++bay) {
    const double sc = (bay + 0.5) * c.bay_width_m, sill = y0 + c.sill_height_m;
    const Opening od{sc - c.window_design_width_m / 2, sc + c.window_design_width_m / 2, sill,
                     sill + c.window_design_height_m};
    // Built: wider as in the paper, plus a per-window deviation of size and position.
    const double w = c.window_asbuilt_width_m + c.window_deviation_m * dev(rng);
    const double h = c.window_asbuilt_height_m + c.window_deviation_m * dev(rng);
    const double s_off = c.window_deviation_m * dev(rng), y_off = c.window_deviation_m * dev(rng);
    char label[32];
    std::snprintf(label, sizeof label, "%s%d-%02d", tag.c_str(), storey + 1, bay + 1);
    // A window replaced by a wider (or narrower) one: the opening widened about its centre.
    const auto extra = c.window_extra_width_m.find(label);
    const double widen = extra == c.window_extra_width_m.end() ? 0 : extra->second / 2;
    const Opening ob{sc + s_off - w / 2 - widen, sc + s_off + w / 2 + widen, sill + y_off,
                     sill + y_off + h};
    design_openings.push_back(od);
    built_openings.push_back(ob);

    AddWindowPair(c, f, label, od, ob, b);
  }
  CadElement wall_d, wall_b;
  wall_d.name = wall_b.name =
      ElementName(c, "IfcWallStandardCase", tag + std::to_string(storey + 1));
  AddWallWithOpenings(wall_d, L, f.length_m, y0, y1, c.wall_thickness_m, design_openings);
  AddWallWithOpenings(wall_b, L, f.length_m, y0, y1, c.wall_thickness_m, built_openings);
  AddBoth(std::move(wall_d), std::move(wall_b), b);
}

// Columns on every bay line of facade f (the right end is the next facade's left end).
void AddColumns(const SiteConfig& c, const Facade& f, const std::string& tag, int bays,
                double height, SynthBuilding* b) {
  const Local L{f};
  for (int k = 0; k < bays; ++k) {
    CadElement col;
    char label[32];
    std::snprintf(label, sizeof label, "%s%02d", tag.c_str(), k);
    col.name = ElementName(c, "IfcColumn", label);
    const double s = k * c.bay_width_m, half = c.column_size_m / 2;
    AddLocalBox(col, L, s - half, s + half, 0, height, -c.column_proud_m,
                c.column_size_m - c.column_proud_m, SynthMaterial::kConcrete);
    AddBoth(col, col, b);
  }
}

// Floor slabs above each storey (the roof is the last), overhanging the walls.
void AddSlabs(const SiteConfig& c, double lx, double lz, SynthBuilding* b) {
  for (int k = 1; k <= c.storeys; ++k) {
    CadElement slab;
    slab.name = ElementName(c, "IfcSlab", "L" + std::to_string(k));
    const Facade& s = b->facades[0];
    const Local L{s};
    const double o = c.slab_overhang_m + c.column_proud_m;
    AddLocalBox(slab, L, -o, lx + o, k * c.storey_height_m - c.slab_thickness_m,
                k * c.storey_height_m, -o, lz + o, SynthMaterial::kConcrete);
    AddBoth(slab, slab, b);
  }
}

}  // namespace

SynthBuilding BuildProceduralBuilding(const SiteConfig& c, std::mt19937_64& rng) {
  SynthBuilding b;
  const double lx = c.bays * c.bay_width_m, lz = c.bays_side * c.bay_width_m;
  const double height = c.storeys * c.storey_height_m;
  b.facades = synth_detail::MakeFacades(0, lx, -lz, 0, 0, height);
  for (CadModel* m : {&b.design, &b.asbuilt}) {
    m->materials = SynthMaterialNames();
    m->up_axis = kUp;
    m->up_axis_source = "synthetic (+Y up)";
  }
  std::normal_distribution<double> dev(0.0, 1.0);
  for (const Facade& f : b.facades) {
    const bool has_windows = std::find(c.window_facades.begin(), c.window_facades.end(), f.name) !=
                             c.window_facades.end();
    const int bays = static_cast<int>(std::lround(f.length_m / c.bay_width_m));
    const std::string tag(1, static_cast<char>(std::toupper(f.name[0])));
    for (int storey = 0; storey < c.storeys; ++storey)
      AddStorey(c, f, tag, storey, has_windows ? bays : 0, dev, rng, &b);
    AddColumns(c, f, tag, bays, height, &b);
  }
  AddSlabs(c, lx, lz, &b);
  b.asbuilt.elements.push_back(synth_detail::MakeGround(lx / 2, -lz / 2, 0.0, 150.0));
  return b;
}

}  // namespace plumbline
