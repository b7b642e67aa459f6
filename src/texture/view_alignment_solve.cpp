// AlignViews' one least-squares solve over all planes' measurements (view_alignment_stages.hpp),
// robustified by dropping the outliers once.
#include <algorithm>
#include <vector>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>

#include "view_alignment_stages.hpp"

namespace plumbline::texture_detail::alignment {
namespace {

constexpr double kPriorWeight = 0.01;  // per parameter, against one measurement's unit weight
constexpr double kOutlierFactor = 3;   // residual over this times the median is dropped

// One measurement's equations: A_u theta_u + A_v theta_v = b, image pixels.
struct Row {
  Eigen::Matrix<double, 2, Eigen::Dynamic> A_u, A_v;
  Eigen::Vector2d b;
};

Eigen::Matrix<double, 2, Eigen::Dynamic> Basis(const Eigen::Vector2d& px, const ViewCorrection& c,
                                               int dim) {
  Eigen::Matrix<double, 2, Eigen::Dynamic> B =
      Eigen::Matrix<double, 2, Eigen::Dynamic>::Zero(2, dim);
  B(0, 0) = B(1, 1) = 1;
  if (dim == 4) {
    const Eigen::Vector2d q = (px - c.principal_px) / c.focal_px;
    B(0, 2) = q.x(), B(0, 3) = -q.y();
    B(1, 2) = q.y(), B(1, 3) = q.x();
  }
  return B;
}

std::vector<Row> RowsOf(const std::vector<Measurement>& all, const ViewCorrections& corrections,
                        int dim) {
  std::vector<Row> rows;
  rows.reserve(all.size());
  for (const auto& m : all) {
    const ViewCorrection &cu = corrections.keyframes[m.u], &cv_ = corrections.keyframes[m.v];
    const double w = m.pixels_per_m;
    Row row;
    row.A_u = -w * m.Jinv_u * Basis(m.px_u, cu, dim);
    row.A_v = w * m.Jinv_v * Basis(m.px_v, cv_, dim);
    row.b = w * (m.s_m + m.Jinv_v * cv_.At(m.px_v) - m.Jinv_u * cu.At(m.px_u));
    rows.push_back(std::move(row));
  }
  return rows;
}

// The least-squares parameters over the kept rows. Normal equations, sparse: each measurement
// couples two views only (a site of thousands of keyframes would not fit a dense matrix).
Eigen::VectorXd SolveKept(const std::vector<Measurement>& all, const std::vector<Row>& rows,
                          const Solution& s, int dim) {
  const int n = s.slots * dim;
  std::vector<Eigen::Triplet<double>> triplets;
  triplets.reserve(n + 4 * dim * dim * all.size());
  for (int k = 0; k < n; ++k) triplets.emplace_back(k, k, kPriorWeight);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(n);
  auto add_block = [&](int r0, int c0, const Eigen::MatrixXd& block) {
    for (int r = 0; r < block.rows(); ++r)
      for (int c = 0; c < block.cols(); ++c) triplets.emplace_back(r0 + r, c0 + c, block(r, c));
  };
  for (size_t i = 0; i < all.size(); ++i) {
    if (!s.keep[i]) continue;
    const int iu = s.slot[all[i].u] * dim, iv = s.slot[all[i].v] * dim;
    const Row& row = rows[i];
    add_block(iu, iu, row.A_u.transpose() * row.A_u);
    add_block(iv, iv, row.A_v.transpose() * row.A_v);
    add_block(iu, iv, row.A_u.transpose() * row.A_v);
    add_block(iv, iu, row.A_v.transpose() * row.A_u);
    g.segment(iu, dim) += row.A_u.transpose() * row.b;
    g.segment(iv, dim) += row.A_v.transpose() * row.b;
  }
  Eigen::SparseMatrix<double> H(n, n);
  H.setFromTriplets(triplets.begin(), triplets.end());  // duplicates are summed
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(H);
  return solver.info() == Eigen::Success ? Eigen::VectorXd(solver.solve(g))
                                         : Eigen::VectorXd::Zero(n);
}

// Fills s->residual for every measurement; returns those of the kept ones.
std::vector<double> UpdateResiduals(const std::vector<Measurement>& all,
                                    const std::vector<Row>& rows, int dim, Solution* s) {
  std::vector<double> kept_residuals;
  for (size_t i = 0; i < all.size(); ++i) {
    const Row& row = rows[i];
    s->residual[i] = (row.A_u * s->theta.segment(s->slot[all[i].u] * dim, dim) +
                      row.A_v * s->theta.segment(s->slot[all[i].v] * dim, dim) - row.b)
                         .norm();
    if (s->keep[i]) kept_residuals.push_back(s->residual[i]);
  }
  return kept_residuals;
}

}  // namespace

Solution SolveCorrections(const std::vector<Measurement>& all, const ViewCorrections& corrections,
                          int keyframe_count, int dim) {
  Solution s;
  s.slot.assign(keyframe_count, -1);
  for (const auto& m : all)
    for (int k : {m.u, m.v})
      if (s.slot[k] < 0) s.slot[k] = s.slots++;
  const std::vector<Row> rows = RowsOf(all, corrections, dim);
  s.keep.assign(all.size(), 1);
  s.theta = Eigen::VectorXd::Zero(s.slots * dim);
  s.residual.assign(all.size(), 0);
  for (int round = 0; round < 2; ++round) {
    s.theta = SolveKept(all, rows, s, dim);
    std::vector<double> kept_residuals = UpdateResiduals(all, rows, dim, &s);
    if (round == 1 || kept_residuals.empty()) break;
    std::nth_element(kept_residuals.begin(), kept_residuals.begin() + kept_residuals.size() / 2,
                     kept_residuals.end());
    const double limit = std::max(kOutlierFactor * kept_residuals[kept_residuals.size() / 2], 0.05);
    for (size_t i = 0; i < all.size(); ++i) s.keep[i] = s.residual[i] <= limit;
  }
  return s;
}

}  // namespace plumbline::texture_detail::alignment
