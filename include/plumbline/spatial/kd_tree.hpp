// A static 3D kd-tree for nearest-neighbour queries over map points (paper section 5.4: "the
// nearest point of the point cloud to the selected vertex"). Built once, queried read-only from
// any thread. Balanced by median splits on the widest axis; leaves of up to 8 points. A large
// tree builds its two halves on two threads.
#pragma once

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace plumbline {

class KdTree {
 public:
  KdTree() = default;
  explicit KdTree(std::vector<Eigen::Vector3d> points);

  struct Neighbour {
    int index = -1;  // into the points given to the constructor
    double distance = 0;
  };
  // The nearest point to `query`, or nullopt for an empty tree.
  std::optional<Neighbour> Nearest(const Eigen::Vector3d& query) const;
  // All points within `radius` of `query` (unordered).
  std::vector<int> Radius(const Eigen::Vector3d& query, double radius) const;

  std::size_t size() const { return points_.size(); }
  const Eigen::Vector3d& point(int i) const { return points_[i]; }

 private:
  struct Node {
    // Leaf: [begin, end) into sorted_/order_; inner: split axis/value and children.
    int begin = 0, end = 0;
    int left = -1, right = -1;
    int axis = 0;
    double split = 0;
  };
  struct Entry {
    Eigen::Vector3d p;
    int index;
  };
  static int Split(std::vector<Entry>& entries, int begin, int end, std::vector<Node>& nodes);
  static int Build(std::vector<Entry>& entries, int begin, int end, std::vector<Node>& nodes);
  void NearestIn(int node, const Eigen::Vector3d& q, Neighbour& best, double& best_sq) const;
  void RadiusIn(int node, const Eigen::Vector3d& q, double r_sq, double r,
                std::vector<int>& out) const;

  std::vector<Eigen::Vector3d> points_;  // as given
  std::vector<Eigen::Vector3d> sorted_;  // in tree order: a leaf's points lie side by side
  std::vector<int> order_;               // sorted_[i] is points_[order_[i]]
  std::vector<Node> nodes_;
};

}  // namespace plumbline
