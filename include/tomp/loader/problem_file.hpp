// SPDX-License-Identifier: Apache-2.0
// The problem-file loader: reads a TOML problem file (docs/problem-files.md, the contract
// in problem-format.md) and builds the same tomp::ocp::Problem or tomp::nlp::NlpProblem a
// C++ program would build through the public API, with exact gradients through the
// compiled expressions. Every input error throws tomp::ParseError (malformed TOML or
// expression: file, key, expression, column) or tomp::InvalidArgument (an inconsistent
// problem), with one complete message.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

#include "tomp/nlp/problem.hpp"
#include "tomp/nlp/slsqp_options.hpp"
#include "tomp/nlp/solver.hpp"
#include "tomp/ocp/options.hpp"
#include "tomp/ocp/problem.hpp"

namespace tomp::loader {

/// One `--set NAME=VALUE`: overrides a constant of the file or an option. The value is
/// text and is read with the type the constant or the option expects: for a constant an
/// expression of constants (a number, or e.g. "2*g"), for an option its type (a number, an
/// integer, true/false, or the name of a choice). A name that is both a constant of the file
/// and an option overrides the constant.
struct Override {
  std::string name;
  std::string value;
};

/// The optional [reference] table: what a correct solve of the file reaches.
struct Reference {
  double objective = 0.0;  ///< the objective as stated (maximize: the maximum)
  double tolerance = 0.0;  ///< absolute
  std::string note;        ///< free text
};

/// A static NLP file, ready for nlp::minimize: problem.gradients is exact (dual numbers,
/// nlp::make_ad_problem), or empty with `gradients = "forward"` / `"central"` so that
/// minimize() uses differences (options.central_differences set accordingly).
struct NlpFile {
  nlp::NlpProblem problem;                  ///< f is the objective as minimized (−f for maximize)
  Eigen::VectorXd guess;                    ///< one entry per variable, in file order
  std::vector<std::string> variable_names;  ///< in file order
  std::vector<std::string> constraint_names;  ///< rows of c: equalities first, then inequalities
  bool maximize = false;                      ///< the file says maximize
  nlp::SlsqpOptions options;                  ///< from [options] and the overrides
  /// The backend (`nlp_solver`); options holds the fields every backend reads (see
  /// nlp::SolverOptions::common): solve with SolverOptions{.solver = solver, .common = options}.
  nlp::NlpSolver solver = nlp::NlpSolver::kSlsqp;
};

/// An optimal-control file, ready for ocp::solve.
struct OcpFile {
  ocp::Problem problem;
  ocp::SolveOptions options;  ///< from [options] and the overrides
};

/// A loaded problem file.
struct ProblemFile {
  std::string path;                    ///< the file name as given
  std::string title;                   ///< the file's title (may be empty)
  std::optional<Reference> reference;  ///< the [reference] table, when present
  std::variant<NlpFile, OcpFile> content;

  bool is_ocp() const { return std::holds_alternative<OcpFile>(content); }
};

/// One option of the [options] table (and of `--set`), for help texts and documentation.
struct OptionDescription {
  std::string name;           ///< the key, e.g. "ode_tolerance"
  std::string type;           ///< "number", "integer", "string" or "boolean"
  std::string default_value;  ///< the default as written in a file
  std::string description;    ///< one sentence
  bool ocp = true;            ///< accepted in optimal-control files
  bool nlp = true;            ///< accepted in NLP files
};

/// Every option a problem file may set, in the order of the documentation.
const std::vector<OptionDescription>& option_descriptions();

/// Reads and checks a problem file. An override whose name is neither a constant of the
/// file nor an option is an input error.
ProblemFile load_problem_file(const std::filesystem::path& path,
                              std::span<const Override> overrides = {});

/// The same from text; file_name is used in messages.
ProblemFile parse_problem_file(std::string_view toml_text,
                               std::string_view file_name,
                               std::span<const Override> overrides = {});

}  // namespace tomp::loader
