// SPDX-License-Identifier: Apache-2.0
// `--checkpoint FILE` / `--resume FILE`: the current iterate of a solve as a small JSON file
// (fingerprint of the problem, iteration, objective, the NLP vector x), written atomically
// after every iteration and read back to continue a solve from it.
#pragma once

#include <Eigen/Core>
#include <string>

#include "tomp/loader/problem_file.hpp"

namespace tomp::cli {

/// A hex FNV-1a hash of what fixes the layout of the NLP vector: the kind, and for an OCP the
/// names of states, parameters and controls with each control's knot count and order, for an
/// NLP the names of the variables and constraints. Two files with the same fingerprint have
/// NLP vectors of the same meaning (values such as bounds or constants may differ).
std::string problem_fingerprint(const loader::ProblemFile& file);

/// Writes {"tomp_checkpoint": 1, "fingerprint", "iteration", "objective", "x"} atomically
/// (io::write_file_atomically): an interrupted write leaves the previous checkpoint.
void write_checkpoint(const std::string& path,
                      const std::string& fingerprint,
                      int iteration,
                      double objective,
                      const Eigen::VectorXd& x);

/// The x of a checkpoint. Throws UsageError (exit 2) when the file cannot be read, is not a
/// checkpoint, or was written for another problem (its fingerprint differs).
Eigen::VectorXd read_checkpoint(const std::string& path, const std::string& fingerprint);

}  // namespace tomp::cli
