// SPDX-License-Identifier: Apache-2.0
// A fresh, empty folder for the running test. ctest runs every test in a process of its own
// and several at once (-j2), and the release and sanitizer runs may share a machine: a folder
// named after the fixture alone is removed by one test while another writes into it. The name
// carries the test's full name and the process id, so no two running tests share one.
#pragma once

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <string>

namespace tomp::testing {

/// Creates (after removing any leftover) and returns
/// `<temp>/<prefix>_<Suite>_<Test>_<pid>`; the fixture's TearDown removes it.
inline std::filesystem::path fresh_scratch_folder(const std::string& prefix) {
  const auto* test = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = prefix + "_" + test->test_suite_name() + "_" + test->name() + "_" +
                     std::to_string(::getpid());
  for (auto& c : name) {
    if (c == '/') {
      c = '_';  // parameterized tests are named "Suite/Test/0"
    }
  }
  const auto folder = std::filesystem::temp_directory_path() / name;
  std::filesystem::remove_all(folder);
  std::filesystem::create_directories(folder);
  return folder;
}

}  // namespace tomp::testing
