// SPDX-License-Identifier: Apache-2.0
// Benchmark: the cost of SLSQP's QP (LSEI) on multiple shooting's structure, elimination of
// the continuity rows by pivots (condensing: node states expressed by the controls) against
// the orthogonal elimination of the same rows (the dense path), in the same run.
// The QP is shaped like the transcription's (src/ocp/transcription.hpp): x = [control knots |
// node states], N segments, `states` node states s_1..s_N (s_0 fixed), `controls` linear
// controls with N + 1 knots each; continuity rows s_{k+1} - A_k s_k - B_k (w_k, w_{k+1}) = r_k;
// E upper triangular and dense (SLSQP's D^1/2 L' of a dense quasi-Newton matrix); both bounds
// of every control knot. Prints milliseconds per solve (median of the repetitions), the ratio,
// the largest difference of the two solutions, and the growth exponents of each path in the
// number of states (at fixed N) and of segments (at fixed states).
// --smoke runs the smallest sizes once.
#include <fmt/format.h>

#include <Eigen/Dense>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "tomp/linalg/lsei.hpp"

namespace {

struct ShootingQp {
  Eigen::MatrixXd e, c, g;
  Eigen::VectorXd f, d, h;
};

ShootingQp make_qp(int segments, int states, int controls, std::mt19937& rng) {
  std::normal_distribution<double> normal;
  const int knots = segments + 1;
  const int n_controls = knots * controls;
  const int n = n_controls + segments * states;
  ShootingQp qp;
  qp.e = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    qp.e(i, i) = 1.0 + std::abs(normal(rng));
    for (int j = i + 1; j < n; ++j) qp.e(i, j) = 0.1 * normal(rng);
  }
  qp.f = Eigen::VectorXd::NullaryExpr(n, [&] { return normal(rng); });
  const int mc = segments * states;
  qp.c = Eigen::MatrixXd::Zero(mc, n);
  qp.d.resize(mc);
  const double gain = 1.0 / std::sqrt(static_cast<double>(states));  // A_k of norm ~1
  for (int k = 0; k < segments; ++k) {
    for (int i = 0; i < states; ++i) {
      const int row = k * states + i;
      qp.c(row, n_controls + k * states + i) = 1.0;  // s_{k+1}
      for (int j = 0; j < 2 * controls; ++j) qp.c(row, k * controls + j) = -0.5 * normal(rng);
      if (k > 0)
        for (int j = 0; j < states; ++j)
          qp.c(row, n_controls + (k - 1) * states + j) = -gain * normal(rng);
      qp.d(row) = 0.1 * normal(rng);
    }
  }
  qp.g = Eigen::MatrixXd::Zero(2 * n_controls, n);
  qp.h = Eigen::VectorXd::Constant(2 * n_controls, -0.5);  // |w| <= 0.5: some are active
  for (int i = 0; i < n_controls; ++i) {
    qp.g(i, i) = 1.0;
    qp.g(n_controls + i, i) = -1.0;
  }
  return qp;
}

struct Timing {
  double ms = 0.0;
  Eigen::VectorXd x;
  int pivot_rows = 0;
  bool ok = false;
};

Timing time_solve(const ShootingQp& qp, bool pivots, int repetitions) {
  tomp::linalg::LseiSolver lsei;
  lsei.set_pivot_elimination(pivots);
  Eigen::VectorXd x, multipliers;
  std::vector<double> ms;
  Timing t;
  for (int r = 0; r < repetitions; ++r) {
    const auto start = std::chrono::steady_clock::now();
    const auto status = lsei.solve(qp.e, qp.f, qp.c, qp.d, qp.g, qp.h, x, multipliers);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
    t.ok = status == tomp::linalg::LsqStatus::kOk;
  }
  std::nth_element(ms.begin(), ms.begin() + static_cast<std::ptrdiff_t>(ms.size() / 2), ms.end());
  t.ms = ms[ms.size() / 2];
  t.x = x;
  t.pivot_rows = lsei.pivot_rows();
  return t;
}

double exponent(double t1, double t2, double size1, double size2) {
  return std::log(t2 / t1) / std::log(size2 / size1);
}

}  // namespace

int main(int argc, char** argv) {
  const bool smoke = argc > 1 && std::strcmp(argv[1], "--smoke") == 0;
  const int controls = 2;
  const int repetitions = smoke ? 1 : 5;
  const std::vector<int> segment_counts =
      smoke ? std::vector<int>{8} : std::vector<int>{12, 25, 50, 100};
  const std::vector<int> state_counts = smoke ? std::vector<int>{4} : std::vector<int>{4, 8, 16};
  fmt::print(
      "LSEI on multiple shooting's QP: {} controls (linear, N + 1 knots), E dense, "
      "median of {} solves\n",
      controls,
      repetitions);
  fmt::print("{:>4} {:>7} {:>6} {:>6} {:>12} {:>14} {:>8} {:>10}\n",
             "N",
             "states",
             "n",
             "rows",
             "pivots ms",
             "orthogonal ms",
             "ratio",
             "max |dx|");
  std::mt19937 rng(7);
  // ms[segment index][state index] for both paths.
  std::vector<std::vector<double>> pivot_ms(segment_counts.size()),
      orthogonal_ms(segment_counts.size());
  bool all_ok = true;
  for (std::size_t a = 0; a < segment_counts.size(); ++a) {
    for (const int states : state_counts) {
      const int segments = segment_counts[a];
      const ShootingQp qp = make_qp(segments, states, controls, rng);
      const Timing pivot = time_solve(qp, true, repetitions);
      const Timing orthogonal = time_solve(qp, false, repetitions);
      const double dx = (pivot.x - orthogonal.x).cwiseAbs().maxCoeff();
      const bool ok = pivot.ok && orthogonal.ok && pivot.pivot_rows == qp.c.rows() &&
                      orthogonal.pivot_rows == 0 && dx < 1e-8;
      all_ok = all_ok && ok;
      pivot_ms[a].push_back(pivot.ms);
      orthogonal_ms[a].push_back(orthogonal.ms);
      fmt::print("{:>4} {:>7} {:>6} {:>6} {:>12.3f} {:>14.3f} {:>8.1f} {:>10.1e}{}\n",
                 segments,
                 states,
                 qp.e.cols(),
                 qp.c.rows(),
                 pivot.ms,
                 orthogonal.ms,
                 orthogonal.ms / pivot.ms,
                 dx,
                 ok ? "" : "  FAILED (status, pivot rows or solutions differ)");
    }
  }
  if (!smoke) {
    // Growth exponents of both paths between two table entries (segment index, state index).
    using Entry = std::pair<std::size_t, std::size_t>;
    auto growth = [&](const std::string& label, Entry from, Entry to, double size1, double size2) {
      auto ms = [](const auto& table, Entry at) { return table[at.first][at.second]; };
      fmt::print("growth exponent in {}: pivots {:.2f}, orthogonal {:.2f}\n",
                 label,
                 exponent(ms(pivot_ms, from), ms(pivot_ms, to), size1, size2),
                 exponent(ms(orthogonal_ms, from), ms(orthogonal_ms, to), size1, size2));
    };
    const std::size_t last_n = segment_counts.size() - 1, last_s = state_counts.size() - 1;
    const double n1 = segment_counts.front(), n2 = segment_counts.back();
    const double s1 = state_counts.front(), s2 = state_counts.back();
    growth(fmt::format("the states ({} -> {}) at N = {}", s1, s2, n2),
           {last_n, 0},
           {last_n, last_s},
           s1,
           s2);
    growth(fmt::format("the segments ({} -> {}) at {} states", n1, n2, s2),
           {0, last_s},
           {last_n, last_s},
           n1,
           n2);
    growth(fmt::format("segments x states ({} x {} -> {} x {})", n1, s1, n2, s2),
           {0, 0},
           {last_n, last_s},
           n1 * s1,
           n2 * s2);
  }
  fmt::print("{}\n", all_ok ? "both paths agree on every size" : "NOT all sizes agree");
  return all_ok ? 0 : 1;
}
