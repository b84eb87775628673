// SPDX-License-Identifier: Apache-2.0
// The Hock–Schittkowski problems of docs hs-problems.md (shared design set) with hand-derived
// analytic gradients, for the SLSQP tests and the bench/slsqp_hs.cpp benchmark.
// Standard form: minimize f(x) s.t. h(x) = 0 (first), g(x) >= 0, lower <= x <= upper.
#pragma once

#include <Eigen/Core>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <string>
#include <vector>

#include "tomp/nlp/problem.hpp"

namespace tomp::testing {

/// One HS test problem: dimensions, bounds, start, optimum and callables.
struct HsProblem {
  std::string name;
  int n = 0, num_equalities = 0, num_inequalities = 0;
  Eigen::VectorXd lower, upper, x0;
  double f_star = 0.0;
  /// A documented other local minimum that also counts as solved (NaN: none).
  double f_alternative = std::numeric_limits<double>::quiet_NaN();
  std::function<void(const Eigen::VectorXd&, double&, Eigen::VectorXd&)> functions;
  std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&, Eigen::MatrixXd&)> gradients;

  int m() const { return num_equalities + num_inequalities; }
};

namespace hs_detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

inline Eigen::VectorXd vec(std::initializer_list<double> values) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(values.size()));
  Eigen::Index i = 0;
  for (double value : values) v(i++) = value;
  return v;
}

inline Eigen::VectorXd fill(int n, double value) { return Eigen::VectorXd::Constant(n, value); }

inline HsProblem make(std::string name, int n, int meq, int min, double f_star) {
  HsProblem p;
  p.name = std::move(name);
  p.n = n;
  p.num_equalities = meq;
  p.num_inequalities = min;
  p.lower = fill(n, -kInf);
  p.upper = fill(n, kInf);
  p.f_star = f_star;
  return p;
}

inline void rosenbrock(const Eigen::VectorXd& x, double& f, Eigen::VectorXd& g) {
  const double t = x(1) - x(0) * x(0);
  f = 100.0 * t * t + (1.0 - x(0)) * (1.0 - x(0));
  g.resize(2);
  g(0) = -400.0 * x(0) * t - 2.0 * (1.0 - x(0));
  g(1) = 200.0 * t;
}

inline double product_except(const Eigen::VectorXd& x, Eigen::Index skip) {
  double p = 1.0;
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (i != skip) p *= x(i);
  return p;
}

// Constraints shared by HS78 and HS80.
inline void hs78_constraints(const Eigen::VectorXd& x, Eigen::VectorXd& c) {
  c.resize(3);
  c(0) = x.squaredNorm() - 10.0;
  c(1) = x(1) * x(2) - 5.0 * x(3) * x(4);
  c(2) = x(0) * x(0) * x(0) + x(1) * x(1) * x(1) + 1.0;
}

inline void hs78_jacobian(const Eigen::VectorXd& x, Eigen::MatrixXd& a) {
  a.setZero(3, 5);
  a.row(0) = 2.0 * x.transpose();
  a(1, 1) = x(2);
  a(1, 2) = x(1);
  a(1, 3) = -5.0 * x(4);
  a(1, 4) = -5.0 * x(3);
  a(2, 0) = 3.0 * x(0) * x(0);
  a(2, 1) = 3.0 * x(1) * x(1);
}

inline HsProblem rosenbrock_problem(std::string name,
                                    Eigen::VectorXd lower,
                                    Eigen::VectorXd upper,
                                    double f_star) {
  HsProblem p = make(std::move(name), 2, 0, 0, f_star);
  p.lower = std::move(lower);
  p.upper = std::move(upper);
  p.x0 = vec({-2, 1});
  p.functions = [](const Eigen::VectorXd& x, double& f, Eigen::VectorXd& c) {
    Eigen::VectorXd g;
    rosenbrock(x, f, g);
    c.resize(0);
  };
  p.gradients = [](const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::MatrixXd& a) {
    double f = 0.0;
    rosenbrock(x, f, g);
    a.resize(0, 2);
  };
  return p;
}

}  // namespace hs_detail

/// All problems of hs-problems.md, in the order of its table.
inline std::vector<HsProblem> hs_problems() {
  using hs_detail::kInf;
  using hs_detail::make;
  using hs_detail::vec;
  using V = Eigen::VectorXd;
  using M = Eigen::MatrixXd;
  constexpr double pi = std::numbers::pi;
  std::vector<HsProblem> list;

  list.push_back(
      hs_detail::rosenbrock_problem("HS1u", vec({-kInf, -kInf}), vec({kInf, kInf}), 0.0));
  list.push_back(hs_detail::rosenbrock_problem("HS1", vec({-kInf, -1.5}), vec({kInf, kInf}), 0.0));
  {
    HsProblem p =
        hs_detail::rosenbrock_problem("HS2", vec({-kInf, 1.5}), vec({kInf, kInf}), 0.0504261879);
    p.f_alternative = 4.941229318;
    list.push_back(p);
  }
  {
    HsProblem p = make("HS3", 2, 0, 0, 0.0);
    p.lower = vec({-kInf, 0});
    p.x0 = vec({10, 1});
    p.functions = [](const V& x, double& f, V& c) {
      f = x(1) + 1e-5 * (x(1) - x(0)) * (x(1) - x(0));
      c.resize(0);
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({-2e-5 * (x(1) - x(0)), 1.0 + 2e-5 * (x(1) - x(0))});
      a.resize(0, 2);
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS4", 2, 0, 0, 2.666666667);
    p.lower = vec({1, 0});
    p.x0 = vec({1.125, 0.125});
    p.functions = [](const V& x, double& f, V& c) {
      f = std::pow(x(0) + 1.0, 3) / 3.0 + x(1);
      c.resize(0);
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({(x(0) + 1.0) * (x(0) + 1.0), 1.0});
      a.resize(0, 2);
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS45", 5, 0, 0, 1.0);
    p.lower = V::Zero(5);
    p.upper = vec({1, 2, 3, 4, 5});
    p.x0 = vec({2, 2, 2, 2, 2});
    p.functions = [](const V& x, double& f, V& c) {
      f = 2.0 - x.prod() / 120.0;
      c.resize(0);
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g.resize(5);
      for (Eigen::Index i = 0; i < 5; ++i) g(i) = -hs_detail::product_except(x, i) / 120.0;
      a.resize(0, 5);
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS6", 2, 1, 0, 0.0);
    p.x0 = vec({-1.2, 1});
    p.functions = [](const V& x, double& f, V& c) {
      f = (1.0 - x(0)) * (1.0 - x(0));
      c = vec({10.0 * (x(1) - x(0) * x(0))});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({-2.0 * (1.0 - x(0)), 0.0});
      a.resize(1, 2);
      a << -20.0 * x(0), 10.0;
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS7", 2, 1, 0, -1.732050808);
    p.x0 = vec({2, 2});
    p.functions = [](const V& x, double& f, V& c) {
      const double q = 1.0 + x(0) * x(0);
      f = std::log(q) - x(1);
      c = vec({q * q + x(1) * x(1) - 4.0});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      const double q = 1.0 + x(0) * x(0);
      g = vec({2.0 * x(0) / q, -1.0});
      a.resize(1, 2);
      a << 4.0 * x(0) * q, 2.0 * x(1);
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS9", 2, 1, 0, -0.5);
    p.x0 = vec({0, 0});
    p.functions = [pi](const V& x, double& f, V& c) {
      f = std::sin(pi * x(0) / 12.0) * std::cos(pi * x(1) / 16.0);
      c = vec({4.0 * x(0) - 3.0 * x(1)});
    };
    p.gradients = [pi](const V& x, V& g, M& a) {
      g = vec({pi / 12.0 * std::cos(pi * x(0) / 12.0) * std::cos(pi * x(1) / 16.0),
               -pi / 16.0 * std::sin(pi * x(0) / 12.0) * std::sin(pi * x(1) / 16.0)});
      a.resize(1, 2);
      a << 4.0, -3.0;
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS28", 3, 1, 0, 0.0);
    p.x0 = vec({-4, 1, 1});
    p.functions = [](const V& x, double& f, V& c) {
      f = (x(0) + x(1)) * (x(0) + x(1)) + (x(1) + x(2)) * (x(1) + x(2));
      c = vec({x(0) + 2.0 * x(1) + 3.0 * x(2) - 1.0});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec(
          {2.0 * (x(0) + x(1)), 2.0 * (x(0) + x(1)) + 2.0 * (x(1) + x(2)), 2.0 * (x(1) + x(2))});
      a.resize(1, 3);
      a << 1.0, 2.0, 3.0;
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS39", 4, 2, 0, -1.0);
    p.x0 = vec({2, 2, 2, 2});
    p.functions = [](const V& x, double& f, V& c) {
      f = -x(0);
      c = vec({x(1) - x(0) * x(0) * x(0) - x(2) * x(2), x(0) * x(0) - x(1) - x(3) * x(3)});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({-1, 0, 0, 0});
      a.resize(2, 4);
      a << -3.0 * x(0) * x(0), 1.0, -2.0 * x(2), 0.0, 2.0 * x(0), -1.0, 0.0, -2.0 * x(3);
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS42", 4, 2, 0, 13.85786438);
    p.x0 = vec({1, 1, 1, 1});
    p.functions = [](const V& x, double& f, V& c) {
      f = (x - vec({1, 2, 3, 4})).squaredNorm();
      c = vec({x(0) - 2.0, x(2) * x(2) + x(3) * x(3) - 2.0});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = 2.0 * (x - vec({1, 2, 3, 4}));
      a.resize(2, 4);
      a << 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 2.0 * x(2), 2.0 * x(3);
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS46", 5, 2, 0, 0.0);
    p.x0 = vec({0.707107, 1.75, 0.5, 2, 2});
    p.functions = [](const V& x, double& f, V& c) {
      f = std::pow(x(0) - x(1), 2) + std::pow(x(2) - 1.0, 2) + std::pow(x(3) - 1.0, 4) +
          std::pow(x(4) - 1.0, 6);
      c = vec({x(0) * x(0) * x(3) + std::sin(x(3) - x(4)) - 1.0,
               x(1) + std::pow(x(2), 4) * x(3) * x(3) - 2.0});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({2.0 * (x(0) - x(1)),
               -2.0 * (x(0) - x(1)),
               2.0 * (x(2) - 1.0),
               4.0 * std::pow(x(3) - 1.0, 3),
               6.0 * std::pow(x(4) - 1.0, 5)});
      const double cs = std::cos(x(3) - x(4));
      a.resize(2, 5);
      a << 2.0 * x(0) * x(3), 0.0, 0.0, x(0) * x(0) + cs, -cs,  //
          0.0, 1.0, 4.0 * std::pow(x(2), 3) * x(3) * x(3), 2.0 * std::pow(x(2), 4) * x(3), 0.0;
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS48", 5, 2, 0, 0.0);
    p.x0 = vec({3, 5, -3, 2, -2});
    p.functions = [](const V& x, double& f, V& c) {
      f = std::pow(x(0) - 1.0, 2) + std::pow(x(1) - x(2), 2) + std::pow(x(3) - x(4), 2);
      c = vec({x.sum() - 5.0, x(2) - 2.0 * (x(3) + x(4)) + 3.0});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({2.0 * (x(0) - 1.0),
               2.0 * (x(1) - x(2)),
               -2.0 * (x(1) - x(2)),
               2.0 * (x(3) - x(4)),
               -2.0 * (x(3) - x(4))});
      a.resize(2, 5);
      a << 1, 1, 1, 1, 1, 0, 0, 1, -2, -2;
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS51", 5, 3, 0, 0.0);
    p.x0 = vec({2.5, 0.5, 2, -1, 0.5});
    p.functions = [](const V& x, double& f, V& c) {
      f = std::pow(x(0) - x(1), 2) + std::pow(x(1) + x(2) - 2.0, 2) + std::pow(x(3) - 1.0, 2) +
          std::pow(x(4) - 1.0, 2);
      c = vec({x(0) + 3.0 * x(1) - 4.0, x(2) + x(3) - 2.0 * x(4), x(1) - x(4)});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      const double t = x(1) + x(2) - 2.0;
      g = vec({2.0 * (x(0) - x(1)),
               -2.0 * (x(0) - x(1)) + 2.0 * t,
               2.0 * t,
               2.0 * (x(3) - 1.0),
               2.0 * (x(4) - 1.0)});
      a.resize(3, 5);
      a << 1, 3, 0, 0, 0, 0, 0, 1, 1, -2, 0, 1, 0, 0, -1;
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS52", 5, 3, 0, 5.326647564);
    p.x0 = vec({2, 2, 2, 2, 2});
    p.functions = [](const V& x, double& f, V& c) {
      f = std::pow(4.0 * x(0) - x(1), 2) + std::pow(x(1) + x(2) - 2.0, 2) +
          std::pow(x(3) - 1.0, 2) + std::pow(x(4) - 1.0, 2);
      c = vec({x(0) + 3.0 * x(1), x(2) + x(3) - 2.0 * x(4), x(1) - x(4)});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      const double s = 4.0 * x(0) - x(1);
      const double t = x(1) + x(2) - 2.0;
      g = vec({8.0 * s, -2.0 * s + 2.0 * t, 2.0 * t, 2.0 * (x(3) - 1.0), 2.0 * (x(4) - 1.0)});
      a.resize(3, 5);
      a << 1, 3, 0, 0, 0, 0, 0, 1, 1, -2, 0, 1, 0, 0, -1;
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS63", 3, 2, 0, 961.7151721);
    p.lower = V::Zero(3);
    p.x0 = vec({2, 2, 2});
    p.functions = [](const V& x, double& f, V& c) {
      f = 1000.0 - x(0) * x(0) - 2.0 * x(1) * x(1) - x(2) * x(2) - x(0) * x(1) - x(0) * x(2);
      c = vec({8.0 * x(0) + 14.0 * x(1) + 7.0 * x(2) - 56.0, x.squaredNorm() - 25.0});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({-2.0 * x(0) - x(1) - x(2), -4.0 * x(1) - x(0), -2.0 * x(2) - x(0)});
      a.resize(2, 3);
      a << 8.0, 14.0, 7.0, 2.0 * x(0), 2.0 * x(1), 2.0 * x(2);
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS77", 5, 2, 0, 0.24150513);
    p.x0 = vec({2, 2, 2, 2, 2});
    p.functions = [](const V& x, double& f, V& c) {
      f = std::pow(x(0) - 1.0, 2) + std::pow(x(0) - x(1), 2) + std::pow(x(2) - 1.0, 2) +
          std::pow(x(3) - 1.0, 4) + std::pow(x(4) - 1.0, 6);
      c = vec({x(0) * x(0) * x(3) + std::sin(x(3) - x(4)) - 2.0 * std::sqrt(2.0),
               x(1) + std::pow(x(2), 4) * x(3) * x(3) - 8.0 - std::sqrt(2.0)});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({2.0 * (x(0) - 1.0) + 2.0 * (x(0) - x(1)),
               -2.0 * (x(0) - x(1)),
               2.0 * (x(2) - 1.0),
               4.0 * std::pow(x(3) - 1.0, 3),
               6.0 * std::pow(x(4) - 1.0, 5)});
      const double cs = std::cos(x(3) - x(4));
      a.resize(2, 5);
      a << 2.0 * x(0) * x(3), 0.0, 0.0, x(0) * x(0) + cs, -cs,  //
          0.0, 1.0, 4.0 * std::pow(x(2), 3) * x(3) * x(3), 2.0 * std::pow(x(2), 4) * x(3), 0.0;
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS78", 5, 3, 0, -2.91970041);
    p.x0 = vec({-2, 1.5, 2, -1, -1});
    p.functions = [](const V& x, double& f, V& c) {
      f = x.prod();
      hs_detail::hs78_constraints(x, c);
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g.resize(5);
      for (Eigen::Index i = 0; i < 5; ++i) g(i) = hs_detail::product_except(x, i);
      hs_detail::hs78_jacobian(x, a);
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS80", 5, 3, 0, 0.0539498478);
    p.lower = vec({-2.3, -2.3, -3.2, -3.2, -3.2});
    p.upper = vec({2.3, 2.3, 3.2, 3.2, 3.2});
    p.x0 = vec({-2, 2, 2, -1, -1});
    p.functions = [](const V& x, double& f, V& c) {
      f = std::exp(x.prod());
      hs_detail::hs78_constraints(x, c);
    };
    p.gradients = [](const V& x, V& g, M& a) {
      const double e = std::exp(x.prod());
      g.resize(5);
      for (Eigen::Index i = 0; i < 5; ++i) g(i) = e * hs_detail::product_except(x, i);
      hs_detail::hs78_jacobian(x, a);
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS10", 2, 0, 1, -1.0);
    p.x0 = vec({-10, 10});
    p.functions = [](const V& x, double& f, V& c) {
      f = x(0) - x(1);
      c = vec({-3.0 * x(0) * x(0) + 2.0 * x(0) * x(1) - x(1) * x(1) + 1.0});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({1, -1});
      a.resize(1, 2);
      a << -6.0 * x(0) + 2.0 * x(1), 2.0 * x(0) - 2.0 * x(1);
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS12", 2, 0, 1, -30.0);
    p.x0 = vec({0, 0});
    p.functions = [](const V& x, double& f, V& c) {
      f = 0.5 * x(0) * x(0) + x(1) * x(1) - x(0) * x(1) - 7.0 * x(0) - 7.0 * x(1);
      c = vec({25.0 - 4.0 * x(0) * x(0) - x(1) * x(1)});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({x(0) - x(1) - 7.0, 2.0 * x(1) - x(0) - 7.0});
      a.resize(1, 2);
      a << -8.0 * x(0), -2.0 * x(1);
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS15", 2, 0, 2, 306.5);
    p.upper = vec({0.5, kInf});
    p.x0 = vec({-2, 1});
    p.functions = [](const V& x, double& f, V& c) {
      V g;
      hs_detail::rosenbrock(x, f, g);
      c = vec({x(0) * x(1) - 1.0, x(0) + x(1) * x(1)});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      double f = 0.0;
      hs_detail::rosenbrock(x, f, g);
      a.resize(2, 2);
      a << x(1), x(0), 1.0, 2.0 * x(1);
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS21", 2, 0, 1, -99.96);
    p.lower = vec({2, -50});
    p.upper = vec({50, 50});
    p.x0 = vec({-1, -1});
    p.functions = [](const V& x, double& f, V& c) {
      f = 0.01 * x(0) * x(0) + x(1) * x(1) - 100.0;
      c = vec({10.0 * x(0) - x(1) - 10.0});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({0.02 * x(0), 2.0 * x(1)});
      a.resize(1, 2);
      a << 10.0, -1.0;
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS22", 2, 0, 2, 1.0);
    p.x0 = vec({2, 2});
    p.functions = [](const V& x, double& f, V& c) {
      f = std::pow(x(0) - 2.0, 2) + std::pow(x(1) - 1.0, 2);
      c = vec({-x(0) - x(1) + 2.0, -x(0) * x(0) + x(1)});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({2.0 * (x(0) - 2.0), 2.0 * (x(1) - 1.0)});
      a.resize(2, 2);
      a << -1.0, -1.0, -2.0 * x(0), 1.0;
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS35", 3, 0, 1, 0.1111111111);
    p.lower = V::Zero(3);
    p.x0 = vec({0.5, 0.5, 0.5});
    p.functions = [](const V& x, double& f, V& c) {
      f = 9.0 - 8.0 * x(0) - 6.0 * x(1) - 4.0 * x(2) + 2.0 * x(0) * x(0) + 2.0 * x(1) * x(1) +
          x(2) * x(2) + 2.0 * x(0) * x(1) + 2.0 * x(0) * x(2);
      c = vec({3.0 - x(0) - x(1) - 2.0 * x(2)});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({-8.0 + 4.0 * x(0) + 2.0 * x(1) + 2.0 * x(2),
               -6.0 + 4.0 * x(1) + 2.0 * x(0),
               -4.0 + 2.0 * x(2) + 2.0 * x(0)});
      a.resize(1, 3);
      a << -1.0, -1.0, -2.0;
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS65", 3, 0, 1, 0.9535288567);
    p.lower = vec({-4.5, -4.5, -5});
    p.upper = vec({4.5, 4.5, 5});
    p.x0 = vec({-5, 5, 0});
    p.functions = [](const V& x, double& f, V& c) {
      f = std::pow(x(0) - x(1), 2) + std::pow(x(0) + x(1) - 10.0, 2) / 9.0 +
          std::pow(x(2) - 5.0, 2);
      c = vec({48.0 - x.squaredNorm()});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      const double t = 2.0 * (x(0) + x(1) - 10.0) / 9.0;
      g = vec({2.0 * (x(0) - x(1)) + t, -2.0 * (x(0) - x(1)) + t, 2.0 * (x(2) - 5.0)});
      a = -2.0 * x.transpose();
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS104", 8, 0, 6, 3.95116344);
    p.lower = V::Constant(8, 0.1);
    p.upper = V::Constant(8, 10.0);
    p.x0 = vec({6, 3, 0.4, 0.2, 6, 6, 1, 0.5});
    auto objective = [](const V& x) {
      return 0.4 * std::pow(x(0), 0.67) * std::pow(x(6), -0.67) +
             0.4 * std::pow(x(1), 0.67) * std::pow(x(7), -0.67) + 10.0 - x(0) - x(1);
    };
    auto objective_gradient = [](const V& x) {
      const double p1 = 0.4 * std::pow(x(0), 0.67) * std::pow(x(6), -0.67);
      const double p2 = 0.4 * std::pow(x(1), 0.67) * std::pow(x(7), -0.67);
      V g = V::Zero(8);
      g(0) = 0.67 * p1 / x(0) - 1.0;
      g(1) = 0.67 * p2 / x(1) - 1.0;
      g(6) = -0.67 * p1 / x(6);
      g(7) = -0.67 * p2 / x(7);
      return g;
    };
    p.functions = [objective](const V& x, double& f, V& c) {
      f = objective(x);
      c.resize(6);
      c(0) = 1.0 - 0.0588 * x(4) * x(6) - 0.1 * x(0);
      c(1) = 1.0 - 0.0588 * x(5) * x(7) - 0.1 * x(0) - 0.1 * x(1);
      c(2) = 1.0 - 4.0 * x(2) / x(4) - 2.0 * std::pow(x(2), -0.71) / x(4) -
             0.0588 * std::pow(x(2), -1.3) * x(6);
      c(3) = 1.0 - 4.0 * x(3) / x(5) - 2.0 * std::pow(x(3), -0.71) / x(5) -
             0.0588 * std::pow(x(3), -1.3) * x(7);
      c(4) = f - 1.0;
      c(5) = 4.2 - f;
    };
    p.gradients = [objective_gradient](const V& x, V& g, M& a) {
      g = objective_gradient(x);
      a.setZero(6, 8);
      a(0, 0) = -0.1;
      a(0, 4) = -0.0588 * x(6);
      a(0, 6) = -0.0588 * x(4);
      a(1, 0) = -0.1;
      a(1, 1) = -0.1;
      a(1, 5) = -0.0588 * x(7);
      a(1, 7) = -0.0588 * x(5);
      for (int k = 0; k < 2; ++k) {
        const int xi = 2 + k, xd = 4 + k, xs = 6 + k;  // x3/x4, x5/x6, x7/x8
        const int row = 2 + k;
        a(row, xi) = -4.0 / x(xd) + 1.42 * std::pow(x(xi), -1.71) / x(xd) +
                     0.0588 * 1.3 * std::pow(x(xi), -2.3) * x(xs);
        a(row, xd) = 4.0 * x(xi) / (x(xd) * x(xd)) + 2.0 * std::pow(x(xi), -0.71) / (x(xd) * x(xd));
        a(row, xs) = -0.0588 * std::pow(x(xi), -1.3);
      }
      a.row(4) = g.transpose();
      a.row(5) = -g.transpose();
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS113", 10, 0, 8, 24.3062091);
    p.x0 = vec({2, 3, 5, 5, 1, 2, 7, 3, 6, 10});
    p.functions = [](const V& x, double& f, V& c) {
      f = x(0) * x(0) + x(1) * x(1) + x(0) * x(1) - 14.0 * x(0) - 16.0 * x(1) +
          std::pow(x(2) - 10.0, 2) + 4.0 * std::pow(x(3) - 5.0, 2) + std::pow(x(4) - 3.0, 2) +
          2.0 * std::pow(x(5) - 1.0, 2) + 5.0 * x(6) * x(6) + 7.0 * std::pow(x(7) - 11.0, 2) +
          2.0 * std::pow(x(8) - 10.0, 2) + std::pow(x(9) - 7.0, 2) + 45.0;
      c.resize(8);
      c(0) = 105.0 - 4.0 * x(0) - 5.0 * x(1) + 3.0 * x(6) - 9.0 * x(7);
      c(1) = -10.0 * x(0) + 8.0 * x(1) + 17.0 * x(6) - 2.0 * x(7);
      c(2) = 8.0 * x(0) - 2.0 * x(1) - 5.0 * x(8) + 2.0 * x(9) + 12.0;
      c(3) = -3.0 * std::pow(x(0) - 2.0, 2) - 4.0 * std::pow(x(1) - 3.0, 2) - 2.0 * x(2) * x(2) +
             7.0 * x(3) + 120.0;
      c(4) = -5.0 * x(0) * x(0) - 8.0 * x(1) - std::pow(x(2) - 6.0, 2) + 2.0 * x(3) + 40.0;
      c(5) = -0.5 * std::pow(x(0) - 8.0, 2) - 2.0 * std::pow(x(1) - 4.0, 2) - 3.0 * x(4) * x(4) +
             x(5) + 30.0;
      c(6) = -x(0) * x(0) - 2.0 * std::pow(x(1) - 2.0, 2) + 2.0 * x(0) * x(1) - 14.0 * x(4) +
             6.0 * x(5);
      c(7) = 3.0 * x(0) - 6.0 * x(1) - 12.0 * std::pow(x(8) - 8.0, 2) + 7.0 * x(9);
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({2.0 * x(0) + x(1) - 14.0,
               2.0 * x(1) + x(0) - 16.0,
               2.0 * (x(2) - 10.0),
               8.0 * (x(3) - 5.0),
               2.0 * (x(4) - 3.0),
               4.0 * (x(5) - 1.0),
               10.0 * x(6),
               14.0 * (x(7) - 11.0),
               4.0 * (x(8) - 10.0),
               2.0 * (x(9) - 7.0)});
      a.setZero(8, 10);
      a(0, 0) = -4.0;
      a(0, 1) = -5.0;
      a(0, 6) = 3.0;
      a(0, 7) = -9.0;
      a(1, 0) = -10.0;
      a(1, 1) = 8.0;
      a(1, 6) = 17.0;
      a(1, 7) = -2.0;
      a(2, 0) = 8.0;
      a(2, 1) = -2.0;
      a(2, 8) = -5.0;
      a(2, 9) = 2.0;
      a(3, 0) = -6.0 * (x(0) - 2.0);
      a(3, 1) = -8.0 * (x(1) - 3.0);
      a(3, 2) = -4.0 * x(2);
      a(3, 3) = 7.0;
      a(4, 0) = -10.0 * x(0);
      a(4, 1) = -8.0;
      a(4, 2) = -2.0 * (x(2) - 6.0);
      a(4, 3) = 2.0;
      a(5, 0) = -(x(0) - 8.0);
      a(5, 1) = -4.0 * (x(1) - 4.0);
      a(5, 4) = -6.0 * x(4);
      a(5, 5) = 1.0;
      a(6, 0) = -2.0 * x(0) + 2.0 * x(1);
      a(6, 1) = -4.0 * (x(1) - 2.0) + 2.0 * x(0);
      a(6, 4) = -14.0;
      a(6, 5) = 6.0;
      a(7, 0) = 3.0;
      a(7, 1) = -6.0;
      a(7, 8) = -24.0 * (x(8) - 8.0);
      a(7, 9) = 7.0;
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS118", 15, 0, 29, 664.82045);
    p.lower = vec({8, 43, 3, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0});
    p.upper = vec({21, 57, 16, 90, 120, 60, 90, 120, 60, 90, 120, 60, 90, 120, 60});
    p.x0 = vec({20, 55, 15, 20, 60, 20, 20, 60, 20, 20, 60, 20, 20, 60, 20});
    static constexpr double kLin[3] = {2.3, 1.7, 2.2};
    static constexpr double kQuad[3] = {0.0001, 0.0001, 0.00015};
    static constexpr double kUpper[3] = {13.0, 14.0, 13.0};
    static constexpr double kSum[5] = {60.0, 50.0, 70.0, 85.0, 100.0};
    p.functions = [](const V& x, double& f, V& c) {
      f = 0.0;
      for (int i = 0; i < 15; ++i) f += kLin[i % 3] * x(i) + kQuad[i % 3] * x(i) * x(i);
      c.resize(29);
      int row = 0;
      for (int j = 1; j <= 4; ++j) {
        for (int k = 0; k < 3; ++k) {
          const double t = x(3 * j + k) - x(3 * j - 3 + k) + 7.0;
          c(row++) = t;
          c(row++) = kUpper[k] - t;
        }
      }
      for (int k = 0; k < 5; ++k) c(row++) = x(3 * k) + x(3 * k + 1) + x(3 * k + 2) - kSum[k];
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g.resize(15);
      for (int i = 0; i < 15; ++i) g(i) = kLin[i % 3] + 2.0 * kQuad[i % 3] * x(i);
      a.setZero(29, 15);
      int row = 0;
      for (int j = 1; j <= 4; ++j) {
        for (int k = 0; k < 3; ++k) {
          a(row, 3 * j + k) = 1.0;
          a(row, 3 * j - 3 + k) = -1.0;
          ++row;
          a(row, 3 * j + k) = -1.0;
          a(row, 3 * j - 3 + k) = 1.0;
          ++row;
        }
      }
      for (int k = 0; k < 5; ++k) {
        a(row, 3 * k) = a(row, 3 * k + 1) = a(row, 3 * k + 2) = 1.0;
        ++row;
      }
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS14", 2, 1, 1, 1.393464981);
    p.x0 = vec({2, 2});
    p.functions = [](const V& x, double& f, V& c) {
      f = std::pow(x(0) - 2.0, 2) + std::pow(x(1) - 1.0, 2);
      c = vec({x(0) - 2.0 * x(1) + 1.0, -x(0) * x(0) / 4.0 - x(1) * x(1) + 1.0});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({2.0 * (x(0) - 2.0), 2.0 * (x(1) - 1.0)});
      a.resize(2, 2);
      a << 1.0, -2.0, -x(0) / 2.0, -2.0 * x(1);
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS32", 3, 1, 1, 1.0);
    p.lower = V::Zero(3);
    p.x0 = vec({0.1, 0.7, 0.2});
    p.functions = [](const V& x, double& f, V& c) {
      const double s = x(0) + 3.0 * x(1) + x(2);
      f = s * s + 4.0 * std::pow(x(0) - x(1), 2);
      c = vec({1.0 - x.sum(), 6.0 * x(1) + 4.0 * x(2) - std::pow(x(0), 3) - 3.0});
    };
    p.gradients = [](const V& x, V& g, M& a) {
      const double s = x(0) + 3.0 * x(1) + x(2);
      g = vec({2.0 * s + 8.0 * (x(0) - x(1)), 6.0 * s - 8.0 * (x(0) - x(1)), 2.0 * s});
      a.resize(2, 3);
      a << -1.0, -1.0, -1.0, -3.0 * x(0) * x(0), 6.0, 4.0;
    };
    list.push_back(p);
  }
  {
    HsProblem p = make("HS74", 4, 3, 2, 5126.4981);
    p.lower = vec({0, 0, -0.55, -0.55});
    p.upper = vec({1200, 1200, 0.55, 0.55});
    p.x0 = vec({0, 0, 0, 0});
    p.functions = [](const V& x, double& f, V& c) {
      f = 3.0 * x(0) + 1e-6 * std::pow(x(0), 3) + 2.0 * x(1) + (2e-6 / 3.0) * std::pow(x(1), 3);
      c.resize(5);
      c(0) = 1000.0 * std::sin(-x(2) - 0.25) + 1000.0 * std::sin(-x(3) - 0.25) + 894.8 - x(0);
      c(1) = 1000.0 * std::sin(x(2) - 0.25) + 1000.0 * std::sin(x(2) - x(3) - 0.25) + 894.8 - x(1);
      c(2) = 1000.0 * std::sin(x(3) - 0.25) + 1000.0 * std::sin(x(3) - x(2) - 0.25) + 1294.8;
      c(3) = x(3) - x(2) + 0.55;
      c(4) = x(2) - x(3) + 0.55;
    };
    p.gradients = [](const V& x, V& g, M& a) {
      g = vec({3.0 + 3e-6 * x(0) * x(0), 2.0 + 2e-6 * x(1) * x(1), 0.0, 0.0});
      a.setZero(5, 4);
      a(0, 0) = -1.0;
      a(0, 2) = -1000.0 * std::cos(-x(2) - 0.25);
      a(0, 3) = -1000.0 * std::cos(-x(3) - 0.25);
      a(1, 1) = -1.0;
      a(1, 2) = 1000.0 * std::cos(x(2) - 0.25) + 1000.0 * std::cos(x(2) - x(3) - 0.25);
      a(1, 3) = -1000.0 * std::cos(x(2) - x(3) - 0.25);
      a(2, 2) = -1000.0 * std::cos(x(3) - x(2) - 0.25);
      a(2, 3) = 1000.0 * std::cos(x(3) - 0.25) + 1000.0 * std::cos(x(3) - x(2) - 0.25);
      a(3, 2) = -1.0;
      a(3, 3) = 1.0;
      a(4, 2) = 1.0;
      a(4, 3) = -1.0;
    };
    list.push_back(p);
  }
  return list;
}

/// The pass criterion of hs-problems.md: violation <= 1e-6 and f <= f* + 1e-6 max(1, |f*|)
/// (or the same against a documented other local minimum).
inline bool hs_solved(const HsProblem& p, double f, double max_violation) {
  if (!(max_violation <= 1e-6) || !std::isfinite(f)) return false;
  if (f <= p.f_star + 1e-6 * std::max(1.0, std::abs(p.f_star))) return true;
  return std::isfinite(p.f_alternative) &&
         std::abs(f - p.f_alternative) <= 1e-6 * std::max(1.0, std::abs(p.f_alternative));
}

/// Max violation of c for a problem with num_equalities leading equality rows.
inline double hs_max_violation(const HsProblem& p, const Eigen::VectorXd& c) {
  double worst = 0.0;
  for (Eigen::Index j = 0; j < c.size(); ++j)
    worst = std::max(worst, j < p.num_equalities ? std::abs(c(j)) : std::max(0.0, -c(j)));
  return worst;
}

/// The problem as an nlp::NlpProblem (its functions always evaluate); without
/// exact_gradients, no gradients callable (finite differences in minimize()).
inline nlp::NlpProblem nlp_problem_of(const HsProblem& p, bool exact_gradients = true) {
  nlp::NlpProblem q{p.n, p.num_equalities, p.num_inequalities, p.lower, p.upper, {}, {}};
  q.functions = [p](const Eigen::VectorXd& x, double& f, Eigen::VectorXd& c) {
    p.functions(x, f, c);
    return true;
  };
  if (exact_gradients) {
    q.gradients = [p](const Eigen::VectorXd& x, Eigen::VectorXd& g, Eigen::MatrixXd& a) {
      p.gradients(x, g, a);
      return true;
    };
  }
  return q;
}

}  // namespace tomp::testing
