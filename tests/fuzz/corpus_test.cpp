// SPDX-License-Identifier: Apache-2.0
// Replays the fuzz regression corpus without libFuzzer: every file under
// tests/fuzz/data/<target>/ runs through the same case function as the fuzz target, so an
// input once found by `make fuzz` stays fixed (and runs under `make sanitize`).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <vector>

#include "fuzz/expression_case.hpp"
#include "fuzz/loader_case.hpp"
#include "fuzz/slsqp_case.hpp"

namespace {

std::vector<std::filesystem::path> corpus(const char* target) {
  std::vector<std::filesystem::path> files;
  for (const auto& entry : std::filesystem::directory_iterator(
           std::filesystem::path(TOMP_SOURCE_DIR) / "tests/fuzz/data" / target)) {
    if (entry.is_regular_file()) files.push_back(entry.path());
  }
  std::sort(files.begin(), files.end());
  return files;
}

std::vector<std::uint8_t> bytes_of(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(FuzzCorpus, SlsqpCasesHoldEveryInvariant) {
  const auto files = corpus("slsqp");
  ASSERT_FALSE(files.empty()) << "no corpus for slsqp";
  for (const auto& file : files) {
    const auto data = bytes_of(file);
    EXPECT_EQ(tomp::fuzz::run_slsqp_case(data.data(), data.size()), "") << file;
  }
}

TEST(FuzzCorpus, ExpressionCasesThrowOnlyInputErrors) {
  const auto files = corpus("expression");
  ASSERT_FALSE(files.empty()) << "no corpus for expression";
  for (const auto& file : files) {
    const auto data = bytes_of(file);
    EXPECT_EQ(tomp::fuzz::run_expression_case(data.data(), data.size()), "") << file;
  }
}

TEST(FuzzCorpus, LoaderCasesThrowOnlyInputErrors) {
  const auto files = corpus("loader");
  ASSERT_FALSE(files.empty()) << "no corpus for loader";
  for (const auto& file : files) {
    const auto data = bytes_of(file);
    EXPECT_EQ(tomp::fuzz::run_loader_case(data.data(), data.size()), "") << file;
  }
}

TEST(FuzzCorpus, CaseFunctionDetectsNothingOnAPlainProblem) {
  // n = 2, no constraints, all-zero data: min 0 from the origin.
  const std::vector<std::uint8_t> zeros(64, 0);
  EXPECT_EQ(tomp::fuzz::run_slsqp_case(zeros.data(), zeros.size()), "");
}

}  // namespace
