// SPDX-License-Identifier: Apache-2.0
// One fuzz case of the problem-file loader: the input is the text of a problem file. It is
// loaded; an NLP file's functions and gradients are then evaluated once at its guess, an
// optimal-control file's problem is validated. Shared by fuzz/loader_fuzz.cpp (libFuzzer)
// and the replay test tests/fuzz/corpus_test.cpp.
//
// Invariant: only tomp::ParseError or tomp::InvalidArgument may be thrown (an input error);
// anything else (another exception, a crash, a sanitizer report) is a bug.
// Returns "" when it holds, otherwise what failed.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <variant>

#include "tomp/error.hpp"
#include "tomp/loader/problem_file.hpp"

namespace tomp::fuzz {

inline std::string run_loader_case(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    loader::ProblemFile file = loader::parse_problem_file(text, "fuzz.toml");
    if (auto* nlp_file = std::get_if<loader::NlpFile>(&file.content)) {
      const nlp::NlpProblem& problem = nlp_file->problem;
      const Eigen::Index m = problem.num_equalities + problem.num_inequalities;
      double f = 0.0;
      Eigen::VectorXd c = Eigen::VectorXd::Zero(m);
      if (problem.functions) (void)problem.functions(nlp_file->guess, f, c);
      Eigen::VectorXd g = Eigen::VectorXd::Zero(problem.num_variables);
      Eigen::MatrixXd jacobian = Eigen::MatrixXd::Zero(m, problem.num_variables);
      if (problem.gradients) (void)problem.gradients(nlp_file->guess, g, jacobian);
    } else {
      std::get<loader::OcpFile>(file.content).problem.validate();
    }
  } catch (const ParseError&) {
  } catch (const InvalidArgument&) {
  } catch (const std::exception& e) {
    return std::string("unexpected exception: ") + e.what();
  } catch (...) {
    return "unexpected exception of unknown type";
  }
  return "";
}

}  // namespace tomp::fuzz
