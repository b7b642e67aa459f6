#include "plumbline/spatial/kd_tree.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace plumbline {

namespace {
constexpr int kLeafSize = 8;
}

KdTree::KdTree(std::vector<Eigen::Vector3d> points) : points_(std::move(points)) {
  order_.resize(points_.size());
  std::iota(order_.begin(), order_.end(), 0);
  nodes_.reserve(2 * points_.size() / kLeafSize + 2);
  if (!points_.empty()) Build(0, static_cast<int>(points_.size()));
}

int KdTree::Build(int begin, int end) {
  const int id = static_cast<int>(nodes_.size());
  nodes_.push_back({begin, end});
  if (end - begin <= kLeafSize) return id;
  Eigen::Vector3d lo = points_[order_[begin]], hi = lo;
  for (int i = begin; i < end; ++i) {
    lo = lo.cwiseMin(points_[order_[i]]);
    hi = hi.cwiseMax(points_[order_[i]]);
  }
  int axis;
  (hi - lo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(order_.begin() + begin, order_.begin() + mid, order_.begin() + end,
                   [&](int a, int b) { return points_[a][axis] < points_[b][axis]; });
  const double split = points_[order_[mid]][axis];
  const int left = Build(begin, mid);
  const int right = Build(mid, end);
  nodes_[id].axis = axis;
  nodes_[id].split = split;
  nodes_[id].left = left;
  nodes_[id].right = right;
  return id;
}

void KdTree::NearestIn(int n, const Eigen::Vector3d& q, Neighbour& best, double& best_sq) const {
  const Node& node = nodes_[n];
  if (node.left < 0) {
    for (int i = node.begin; i < node.end; ++i) {
      const double d = (points_[order_[i]] - q).squaredNorm();
      if (d < best_sq || (d == best_sq && order_[i] < best.index))
        best_sq = d, best.index = order_[i];
    }
    return;
  }
  const double delta = q[node.axis] - node.split;
  const int near = delta < 0 ? node.left : node.right, far = delta < 0 ? node.right : node.left;
  NearestIn(near, q, best, best_sq);
  if (delta * delta <= best_sq) NearestIn(far, q, best, best_sq);
}

std::optional<KdTree::Neighbour> KdTree::Nearest(const Eigen::Vector3d& query) const {
  if (points_.empty()) return std::nullopt;
  Neighbour best;
  double best_sq = INFINITY;
  NearestIn(0, query, best, best_sq);
  best.distance = std::sqrt(best_sq);
  return best;
}

void KdTree::RadiusIn(int n, const Eigen::Vector3d& q, double r_sq, double r,
                      std::vector<int>& out) const {
  const Node& node = nodes_[n];
  if (node.left < 0) {
    for (int i = node.begin; i < node.end; ++i)
      if ((points_[order_[i]] - q).squaredNorm() <= r_sq) out.push_back(order_[i]);
    return;
  }
  const double delta = q[node.axis] - node.split;
  if (delta <= r) RadiusIn(node.left, q, r_sq, r, out);
  if (delta >= -r) RadiusIn(node.right, q, r_sq, r, out);
}

std::vector<int> KdTree::Radius(const Eigen::Vector3d& query, double radius) const {
  std::vector<int> out;
  if (!points_.empty() && radius >= 0) RadiusIn(0, query, radius * radius, radius, out);
  return out;
}

}  // namespace plumbline
