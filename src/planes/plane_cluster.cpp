#include "plane_cluster.hpp"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <unordered_map>

namespace plumbline::planes_detail {
namespace {

// A dense cell array up to this many cells (16 MiB of labels); a hash of occupied cells beyond.
constexpr std::int64_t kMaxDenseCells = std::int64_t{1} << 22;

// Half of the 5 x 5 neighbourhood (the other half is reached from the neighbour's side).
constexpr int kForward[12][2] = {{1, 0}, {2, 0},  {-2, 1}, {-1, 1}, {0, 1}, {1, 1},
                                 {2, 1}, {-2, 2}, {-1, 2}, {0, 2},  {1, 2}, {2, 2}};

int Find(std::vector<int>& parent, int i) {
  while (parent[i] != i) {
    parent[i] = parent[parent[i]];
    i = parent[i];
  }
  return i;
}

void Union(std::vector<int>& parent, int a, int b) {
  a = Find(parent, a);
  b = Find(parent, b);
  // The smaller root wins, so that the forest does not depend on the order of the unions.
  if (a < b) parent[b] = a;
  if (b < a) parent[a] = b;
}

// The members' bounding box in in-plane coordinates (u, v).
struct PlaneBox {
  double u0 = INFINITY, v0 = INFINITY, u1 = -INFINITY, v1 = -INFINITY;
};

// Fills w.pu, w.pv with the members' in-plane coordinates, per chunk of members, and returns
// their bounding box.
PlaneBox InPlaneCoordinates(const PointPool& pool, const std::vector<int>& members,
                            const PlaneF& plane, WorkerPool& workers, ClusterScratch& w) {
  const int n = static_cast<int>(members.size());
  const Eigen::Vector3f normal(plane.a, plane.b, plane.c);
  Eigen::Index axis;
  normal.cwiseAbs().minCoeff(&axis);
  const Eigen::Vector3f u = normal.cross(Eigen::Vector3f::Unit(axis)).normalized();
  const Eigen::Vector3f v = normal.cross(u);
  w.pu.resize(n);
  w.pv.resize(n);
  const int chunks = (n + kChunk - 1) / kChunk;
  std::vector<Eigen::Vector4f> box(chunks);  // u0, v0, u1, v1
  workers.Run(chunks, [&](int c) {
    Eigen::Vector4f b(INFINITY, INFINITY, -INFINITY, -INFINITY);
    for (int k = c * kChunk, end = std::min(n, k + kChunk); k < end; ++k) {
      const int i = members[k];
      const float pu = u.x() * pool.x[i] + u.y() * pool.y[i] + u.z() * pool.z[i];
      const float pv = v.x() * pool.x[i] + v.y() * pool.y[i] + v.z() * pool.z[i];
      w.pu[k] = pu;
      w.pv[k] = pv;
      b = Eigen::Vector4f(std::min(b[0], pu), std::min(b[1], pv), std::max(b[2], pu),
                          std::max(b[3], pv));
    }
    box[c] = b;
  });
  PlaneBox all;
  for (const Eigen::Vector4f& b : box) {
    all.u0 = std::min<double>(all.u0, b[0]);
    all.v0 = std::min<double>(all.v0, b[1]);
    all.u1 = std::max<double>(all.u1, b[2]);
    all.v1 = std::max<double>(all.v1, b[3]);
  }
  return all;
}

// The occupied cells ("slots") of a square grid over the box, found through a dense array
// (ClusterScratch::grid) or a hash of the cell key.
class CellIndex {
 public:
  CellIndex(const PlaneBox& box, double tolerance, std::vector<int>& grid)
      : u0_(box.u0), v0_(box.v0), grid_(grid) {
    // Cells never fewer than the extent allows to index (a stray point kilometres away).
    cell_ = std::max({tolerance / 2, (box.u1 - box.u0) / 1e9, (box.v1 - box.v0) / 1e9});
    width_ = static_cast<std::int64_t>((box.u1 - box.u0) / cell_) + 1;
    height_ = static_cast<std::int64_t>((box.v1 - box.v0) / cell_) + 1;
    dense_ = width_ * height_ <= kMaxDenseCells;
    grid_.assign(dense_ ? width_ * height_ : 0, -1);
  }
  std::int64_t CellU(float pu) const {
    return std::min<std::int64_t>(width_ - 1, (pu - u0_) / cell_);
  }
  std::int64_t CellV(float pv) const {
    return std::min<std::int64_t>(height_ - 1, (pv - v0_) / cell_);
  }
  // The slot of a cell in the grid, -1 until one is given; created on demand in the hash.
  int& Slot(std::int64_t cu, std::int64_t cv) {
    return dense_ ? grid_[Key(cu, cv)] : hash_.try_emplace(Key(cu, cv), -1).first->second;
  }
  // The slot of a cell, -1 when it is empty or outside the grid.
  int Lookup(std::int64_t cu, std::int64_t cv) const {
    if (cu < 0 || cv < 0 || cu >= width_ || cv >= height_) return -1;
    if (dense_) return grid_[Key(cu, cv)];
    const auto it = hash_.find(Key(cu, cv));
    return it == hash_.end() ? -1 : it->second;
  }

 private:
  std::int64_t Key(std::int64_t cu, std::int64_t cv) const { return cv * width_ + cu; }
  double u0_, v0_, cell_ = 0;
  std::int64_t width_ = 0, height_ = 0;
  bool dense_ = false;
  std::vector<int>& grid_;
  std::unordered_map<std::int64_t, int> hash_;
};

// Bins the n members into cells: w.slot per member, w.cell_u, w.cell_v per slot in order of
// first occupation.
void BinIntoCells(int n, CellIndex& cells, ClusterScratch& w) {
  w.slot.resize(n);
  w.cell_u.clear();
  w.cell_v.clear();
  for (int k = 0; k < n; ++k) {
    const std::int64_t cu = cells.CellU(w.pu[k]);
    const std::int64_t cv = cells.CellV(w.pv[k]);
    int& s = cells.Slot(cu, cv);
    if (s < 0) {
      s = static_cast<int>(w.cell_u.size());
      w.cell_u.push_back(cu);
      w.cell_v.push_back(cv);
    }
    w.slot[k] = s;
  }
}

// Unites every occupied cell with the occupied cells of its 5 x 5 neighbourhood, into w.parent.
void LinkCells(const CellIndex& cells, ClusterScratch& w) {
  const int count = static_cast<int>(w.cell_u.size());
  w.parent.resize(count);
  std::iota(w.parent.begin(), w.parent.end(), 0);
  for (int s = 0; s < count; ++s) {
    for (const auto& d : kForward) {
      const int t = cells.Lookup(w.cell_u[s] + d[0], w.cell_v[s] + d[1]);
      if (t >= 0) Union(w.parent, s, t);
    }
  }
}

}  // namespace

void ClusterInPlane(const PointPool& pool, const std::vector<int>& members, const PlaneF& plane,
                    double tolerance, WorkerPool& workers, ClusterScratch& w,
                    std::vector<int>* label, int* count) {
  *count = 0;
  label->clear();
  const int n = static_cast<int>(members.size());
  if (n == 0) return;
  const PlaneBox box = InPlaneCoordinates(pool, members, plane, workers, w);
  CellIndex cells(box, tolerance, w.grid);
  BinIntoCells(n, cells, w);
  LinkCells(cells, w);

  // Number the patches in order of their first member.
  w.cluster_of_root.assign(w.cell_u.size(), -1);
  label->resize(n);
  for (int k = 0; k < n; ++k) {
    int& c = w.cluster_of_root[Find(w.parent, w.slot[k])];
    if (c < 0) c = (*count)++;
    (*label)[k] = c;
  }
}

}  // namespace plumbline::planes_detail
