// SPDX-License-Identifier: Apache-2.0
// One solve of a problem file, and its report.
#include "run.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <ostream>

#include "interrupt.hpp"
#include "tomp/nlp/minimize.hpp"
#include "tomp/nlp/slsqp_options.hpp"
#include "tomp/ocp/solve.hpp"
#include "tomp/ocp/status.hpp"

namespace tomp::cli {
namespace {

/// The iteration log shared by both kinds of problem, so a user sees one format. A
/// multistart's log has a first column naming the start of each line (its starts may run
/// on several threads at once). A line ends with nlp::step_marker, as in the library's own
/// log: "elastic" (the linearized constraints were inconsistent) or "restoration".
class IterationLog {
 public:
  explicit IterationLog(std::ostream* out, bool multistart = false)
      : out_(out), multistart_(multistart) {}

  void line(int iteration,
            double objective,
            double violation,
            double step,
            double kkt,
            double t,
            const char* marker,
            int start = 0) {
    if (out_ == nullptr) {
      return;
    }
    if (!header_written_) {
      *out_ << (multistart_ ? fmt::format("{:>5} ", "start") : std::string())
            << fmt::format("{:>5} {:>18} {:>11} {:>9} {:>11} {:>9}\n",
                           "iter",
                           "objective",
                           "violation",
                           "step",
                           "kkt",
                           "time/s");
      header_written_ = true;
    }
    *out_ << (multistart_ ? fmt::format("{:>5} ", start) : std::string())
          << fmt::format("{:>5} {:>18.11g} {:>11.3e} {:>9.3g} {:>11.3e} {:>9.3f}{}\n",
                         iteration,
                         objective,
                         violation,
                         step,
                         kkt,
                         t,
                         marker);
    out_->flush();
  }

 private:
  std::ostream* out_;
  bool multistart_ = false;
  bool header_written_ = false;
};

RunResult run_ocp(const loader::OcpFile& file, std::ostream* log, const IterateSink& sink) {
  IterationLog logger(log, file.options.starts > 1);
  ocp::SolveOptions options = file.options;
  options.log = nullptr;
  auto user_callback = options.callback;
  options.callback = [&](const ocp::IterationProgress& p) {
    logger.line(p.iteration,
                p.objective,
                p.violation,
                p.step_length,
                p.kkt,
                p.elapsed_seconds,
                nlp::step_marker(p.elastic, p.restoration),
                p.start);
    if (sink && p.x.size() > 0) {
      sink(p.iteration, p.objective, p.x);
    }
    const auto action = user_callback ? user_callback(p) : nlp::CallbackAction::kContinue;
    // The safe point for a SIGINT/SIGTERM: an accepted iterate (interrupt.hpp).
    return interrupt_signal() != 0 ? nlp::CallbackAction::kStop : action;
  };
  RunResult out;
  auto solution = ocp::solve(file.problem, options);
  out.status = solution.status;
  out.objective = solution.objective;
  out.max_constraint_violation = solution.max_constraint_violation;
  out.iterations = solution.iterations;
  out.seconds = solution.solve_seconds;
  out.result = std::move(solution);
  return out;
}

RunResult run_nlp(const loader::NlpFile& file, std::ostream* log, const IterateSink& sink) {
  IterationLog logger(log);
  nlp::SlsqpOptions options = file.options;
  const double sign = file.maximize ? -1.0 : 1.0;
  const auto start = std::chrono::steady_clock::now();
  auto user_callback = options.callback;
  options.callback = [&](const nlp::IterationRecord& r) {
    const std::chrono::duration<double> elapsed = std::chrono::steady_clock::now() - start;
    logger.line(r.iteration,
                sign * r.objective,
                r.constraint_violation,
                r.step_length,
                r.kkt_measure,
                elapsed.count(),
                nlp::step_marker(r.inconsistent_linearization, r.restoration));
    if (sink && r.x != nullptr) {
      sink(r.iteration, sign * r.objective, *r.x);
    }
    const auto action = user_callback ? user_callback(r) : nlp::CallbackAction::kContinue;
    return interrupt_signal() != 0 ? nlp::CallbackAction::kStop : action;
  };
  RunResult out;
  auto summary = nlp::minimize(
      file.problem, file.guess, nlp::SolverOptions{.solver = file.solver, .common = options});
  out.status = ocp::solve_status_of(summary.status);
  out.objective = sign * summary.objective;
  out.max_constraint_violation = summary.max_constraint_violation;
  out.iterations = summary.iterations;
  out.seconds = summary.wall_seconds;
  out.result = std::move(summary);
  return out;
}

std::string nlp_report(const loader::NlpFile& file, const nlp::SolverSummary& s, double objective) {
  std::string out;
  out +=
      fmt::format("status:                   {}\n", ocp::to_string(ocp::solve_status_of(s.status)));
  out += fmt::format("message:                  {}\n", s.message);
  out += fmt::format(
      "objective:                {:.12g}{}\n", objective, file.maximize ? " (maximized)" : "");
  out += fmt::format("max constraint violation: {:.3e}\n", s.max_constraint_violation);
  out += fmt::format("KKT measure:              {:.3e}\n", s.kkt_measure);
  for (std::size_t i = 0; i < file.variable_names.size(); ++i) {
    out += fmt::format("variable {:<17}{:.12g}\n",
                       file.variable_names[i] + ":",
                       s.x[static_cast<Eigen::Index>(i)]);
  }
  out += fmt::format("iterations:               {}{}\n",
                     s.iterations,
                     nlp::feasibility_counts(s.elastic_iterations, s.restorations));
  out += fmt::format("function evaluations:     {}\n",
                     s.function_evaluations + s.finite_difference_evaluations);
  out += fmt::format("gradient evaluations:     {}\n", s.gradient_evaluations);
  if (s.solver == nlp::NlpSolver::kSlsqp) {
    out += fmt::format("Hessian resets:           {}\n", s.hessian_resets);
  } else {
    out += fmt::format(
        "NLP solver:               {} ({})\n", nlp::to_string(s.solver), s.backend_status);
  }
  out += fmt::format("solve time:               {:.6f} s\n", s.wall_seconds);
  if (s.start_point_clipped) {
    out += "note:                     the guess was clipped into the bounds\n";
  }
  return out;
}

}  // namespace

std::string_view verdict_text(io::ReferenceVerdict verdict) {
  switch (verdict) {
    case io::ReferenceVerdict::kWithin:
      return "within tolerance";
    case io::ReferenceVerdict::kBetter:
      return "better than the reference";
    case io::ReferenceVerdict::kOutside:
      return "outside the tolerance";
    case io::ReferenceVerdict::kNotConverged:
      return "not converged";
  }
  return "unknown";
}

RunResult run(const loader::ProblemFile& file, std::ostream* log) { return run(file, log, {}); }

RunResult run(const loader::ProblemFile& file, std::ostream* log, const IterateSink& sink) {
  if (const auto* ocp_file = std::get_if<loader::OcpFile>(&file.content)) {
    return run_ocp(*ocp_file, log, sink);
  }
  return run_nlp(std::get<loader::NlpFile>(file.content), log, sink);
}

io::ResultContext context_of(const loader::ProblemFile& file) {
  io::ResultContext context;
  context.title = file.title;
  if (file.reference) {
    context.reference = io::ReferenceValue{file.reference->objective, file.reference->tolerance};
  }
  if (const auto* ocp_file = std::get_if<loader::OcpFile>(&file.content)) {
    context.maximize = ocp_file->problem.maximize();
    context.feasibility_tolerance = ocp_file->options.feasibility_tolerance;
  } else {
    const auto& nlp_file = std::get<loader::NlpFile>(file.content);
    context.maximize = nlp_file.maximize;
    context.feasibility_tolerance = nlp_file.options.feasibility_tolerance;
  }
  return context;
}

std::string summary_of(const loader::ProblemFile& file, const RunResult& run) {
  std::string out;
  if (!file.title.empty()) {
    out += fmt::format("problem:                  {}\n", file.title);
  }
  if (const auto* solution = std::get_if<ocp::Solution>(&run.result)) {
    out += solution->full_report();
  } else {
    out += nlp_report(std::get<loader::NlpFile>(file.content),
                      std::get<nlp::SolverSummary>(run.result),
                      run.objective);
  }
  const auto context = context_of(file);
  if (context.reference) {
    const auto comparison = io::compare_with_reference(run.objective,
                                                       run.converged(),
                                                       run.max_constraint_violation,
                                                       context.feasibility_tolerance,
                                                       context.maximize,
                                                       *context.reference);
    out += fmt::format("reference:                {:.12g} (tolerance {:.1e}): error {:+.3e}, {}\n",
                       context.reference->objective,
                       context.reference->tolerance,
                       comparison.error,
                       verdict_text(comparison.verdict));
  }
  return out;
}

}  // namespace tomp::cli
