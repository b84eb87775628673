// SPDX-License-Identifier: Apache-2.0
// The messages of the bounds-checked model vectors and Endpoints accessors
// (model_functions.hpp), out of line so that the header needs no fmt.
#include "tomp/ocp/model_functions.hpp"

#include <fmt/format.h>

#include "tomp/error.hpp"

namespace tomp::ocp::detail {

void throw_out_of_range(const char* name, Eigen::Index index, Eigen::Index size) {
  throw InvalidArgument(
      fmt::format("{}[{}] is out of range: {} has {} entries", name, index, name, size));
}

void throw_endpoint_access(const std::string& call,
                           const char* what,
                           Eigen::Index index,
                           Eigen::Index size) {
  throw InvalidArgument(fmt::format(
      "end.{}: {} {} does not exist (the problem has {} {}(s))", call, what, index, size, what));
}

}  // namespace tomp::ocp::detail
