// Tables 1-3 of the paper: Welch t-tests and a two-factor ANOVA with replication (Boost.Math
// distributions), MSE and standard deviations.
#include <algorithm>
#include <cmath>
#include <numeric>

#include <boost/math/distributions/fisher_f.hpp>
#include <boost/math/distributions/students_t.hpp>

#include "plumbline/eval/paper_experiment.hpp"

namespace plumbline {
namespace {

double Mean(const std::vector<double>& v) {
  return v.empty() ? 0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
}

// Sample variance (n - 1), as Excel's VAR and the paper's tables use.
double Var(const std::vector<double>& v) {
  if (v.size() < 2) return 0;
  const double m = Mean(v);
  double s = 0;
  for (double x : v) s += (x - m) * (x - m);
  return s / (v.size() - 1);
}

MethodStats Stats(const std::vector<ExperimentSample>& samples, const std::string& method) {
  std::vector<double> widths, heights, width_err, height_err, all_err;
  double sq = 0;
  for (const auto& s : samples) {
    if (s.method != method) continue;
    const double e = s.measured_m - s.actual_m;
    (s.width ? widths : heights).push_back(s.measured_m);
    (s.width ? width_err : height_err).push_back(e);
    all_err.push_back(e);
    sq += e * e;
  }
  MethodStats m;
  m.mse_cm2 = all_err.empty() ? 0 : 1e4 * sq / all_err.size();
  m.mean_width_m = Mean(widths);
  m.mean_height_m = Mean(heights);
  m.std_width_cm = 100 * std::sqrt(Var(width_err));
  m.std_height_cm = 100 * std::sqrt(Var(height_err));
  m.std_combined_cm = 100 * std::sqrt(Var(all_err));
  return m;
}

}  // namespace

WelchTest WelchTTest(const std::vector<double>& a, const std::vector<double>& b, double alpha) {
  WelchTest w;
  if (a.size() < 2 || b.size() < 2) return w;
  const double va = Var(a) / a.size(), vb = Var(b) / b.size();
  if (va + vb <= 0) return w;
  w.t = (Mean(a) - Mean(b)) / std::sqrt(va + vb);
  // Welch-Satterthwaite degrees of freedom.
  w.df = (va + vb) * (va + vb) / (va * va / (a.size() - 1) + vb * vb / (b.size() - 1));
  const boost::math::students_t dist(w.df);
  w.t_critical = boost::math::quantile(boost::math::complement(dist, alpha / 2));
  w.p_two_tail = 2 * boost::math::cdf(boost::math::complement(dist, std::abs(w.t)));
  return w;
}

void ComputeExperimentStatistics(ExperimentReport& r) {
  r.paper = Stats(r.samples, "paper");
  r.plane = Stats(r.samples, "plane");
  std::vector<double> cells[2][2];  // [method][width?]
  for (const auto& s : r.samples)
    cells[s.method == "plane"][s.width ? 0 : 1].push_back(s.measured_m);
  r.t_width = WelchTTest(cells[0][0], cells[1][0], r.alpha);
  r.t_height = WelchTTest(cells[0][1], cells[1][1], r.alpha);

  // Two-factor ANOVA with replication: factor A = method (the paper's "Sample"), factor B =
  // width/height; needs the same number of replicates in every cell.
  const size_t n = cells[0][0].size();
  r.anova.clear();
  if (n < 2 || cells[0][1].size() != n || cells[1][0].size() != n || cells[1][1].size() != n)
    return;
  double grand = 0;
  for (auto& row : cells)
    for (auto& c : row) grand += std::accumulate(c.begin(), c.end(), 0.0);
  grand /= 4.0 * n;
  double ss_a = 0, ss_b = 0, ss_ab = 0, ss_w = 0;
  for (int a = 0; a < 2; ++a) {
    const double mean_a = (Mean(cells[a][0]) + Mean(cells[a][1])) / 2;
    ss_a += 2.0 * n * std::pow(mean_a - grand, 2);
  }
  for (int b = 0; b < 2; ++b) {
    const double mean_b = (Mean(cells[0][b]) + Mean(cells[1][b])) / 2;
    ss_b += 2.0 * n * std::pow(mean_b - grand, 2);
  }
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) {
      const double m = Mean(cells[a][b]);
      const double mean_a = (Mean(cells[a][0]) + Mean(cells[a][1])) / 2;
      const double mean_b = (Mean(cells[0][b]) + Mean(cells[1][b])) / 2;
      ss_ab += n * std::pow(m - mean_a - mean_b + grand, 2);
      for (double x : cells[a][b]) ss_w += (x - m) * (x - m);
    }
  const double df_w = 4.0 * (n - 1), ms_w = ss_w / df_w;
  auto row = [&](const std::string& name, double ss, double df) {
    AnovaRow out{name, ss, df, ss / df};
    if (ms_w > 0) {
      out.f = out.ms / ms_w;
      const boost::math::fisher_f dist(df, df_w);
      out.p = boost::math::cdf(boost::math::complement(dist, out.f));
      out.f_critical = boost::math::quantile(boost::math::complement(dist, r.alpha));
    }
    return out;
  };
  r.anova = {row("Sample", ss_a, 1), row("Width/Height", ss_b, 1), row("Interaction", ss_ab, 1),
             AnovaRow{"Within", ss_w, df_w, ms_w}};
}

}  // namespace plumbline
