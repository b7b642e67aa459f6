#include "plumbline/spatial/kd_tree.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <thread>

namespace plumbline {

namespace {
constexpr int kLeafSize = 8;
// Below this many points a second thread costs more than it saves.
constexpr int kParallelFrom = 100000;
}  // namespace

KdTree::KdTree(std::vector<Eigen::Vector3d> points) : points_(std::move(points)) {
  const int n = static_cast<int>(points_.size());
  if (n == 0) return;
  // The points themselves are partitioned (not indices into them): each split then reads memory
  // in order, and a query's leaves are contiguous.
  std::vector<Entry> entries(points_.size());
  for (int i = 0; i < n; ++i) entries[i] = {points_[i], i};
  nodes_.reserve(2 * points_.size() / kLeafSize + 2);
  if (n < kParallelFrom || std::thread::hardware_concurrency() < 2) {
    Build(entries, 0, n, nodes_);
  } else {
    // The root's split here, then its halves at once, each into its own node list, joined after
    // with the right half's node ids shifted past the left's.
    const int root = Split(entries, 0, n, nodes_);
    const int mid = n / 2;  // as Split chose
    std::vector<Node> left_nodes, right_nodes;
    left_nodes.reserve(nodes_.capacity() / 2 + 1);
    right_nodes.reserve(nodes_.capacity() / 2 + 1);
    std::thread left([&] { Build(entries, 0, mid, left_nodes); });
    Build(entries, mid, n, right_nodes);
    left.join();
    const auto append = [&](const std::vector<Node>& part) {
      const int shift = static_cast<int>(nodes_.size());
      for (Node node : part) {
        if (node.left >= 0) node.left += shift, node.right += shift;
        nodes_.push_back(node);
      }
      return shift;
    };
    nodes_[root].left = append(left_nodes);
    nodes_[root].right = append(right_nodes);
  }
  sorted_.resize(entries.size());
  order_.resize(entries.size());
  for (int i = 0; i < n; ++i) sorted_[i] = entries[i].p, order_[i] = entries[i].index;
}

// Adds an inner node for [begin, end) and partitions its points about the median of their widest
// axis; its children are for the caller to build and set.
int KdTree::Split(std::vector<Entry>& entries, int begin, int end, std::vector<Node>& nodes) {
  const int id = static_cast<int>(nodes.size());
  nodes.push_back({begin, end});
  Eigen::Vector3d lo = entries[begin].p, hi = lo;
  for (int i = begin; i < end; ++i) {
    lo = lo.cwiseMin(entries[i].p);
    hi = hi.cwiseMax(entries[i].p);
  }
  int axis;
  (hi - lo).maxCoeff(&axis);
  const int mid = begin + (end - begin) / 2;
  std::nth_element(entries.begin() + begin, entries.begin() + mid, entries.begin() + end,
                   [&](const Entry& a, const Entry& b) { return a.p[axis] < b.p[axis]; });
  nodes[id].axis = axis;
  nodes[id].split = entries[mid].p[axis];
  return id;
}

int KdTree::Build(std::vector<Entry>& entries, int begin, int end, std::vector<Node>& nodes) {
  if (end - begin <= kLeafSize) {
    nodes.push_back({begin, end});
    return static_cast<int>(nodes.size()) - 1;
  }
  const int id = Split(entries, begin, end, nodes);
  const int mid = begin + (end - begin) / 2;
  const int left = Build(entries, begin, mid, nodes);
  const int right = Build(entries, mid, end, nodes);
  nodes[id].left = left;
  nodes[id].right = right;
  return id;
}

void KdTree::NearestIn(int n, const Eigen::Vector3d& q, Neighbour& best, double& best_sq) const {
  const Node& node = nodes_[n];
  if (node.left < 0) {
    for (int i = node.begin; i < node.end; ++i) {
      const double d = (sorted_[i] - q).squaredNorm();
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
      if ((sorted_[i] - q).squaredNorm() <= r_sq) out.push_back(order_[i]);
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
