// SPDX-License-Identifier: Apache-2.0
// The gnuplot script: one panel per state and control, knots and bounds, inline data; and the
// rendering through gnuplot, with a clear error when gnuplot is missing.
#include "tomp/io/plot.hpp"

#include <gtest/gtest.h>
#include <stdlib.h>

#include <fstream>

#include "tests/io/solved_brachistochrone.hpp"
#include "tests/scratch_folder.hpp"
#include "tomp/io/atomic_file.hpp"

namespace tomp::io {
namespace {

namespace fs = std::filesystem;

int count(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + 1)) {
    ++n;
  }
  return n;
}

TEST(GnuplotScript, OnePanelPerVariableWithKnotsAndData) {
  const auto& solved = testing::solved_brachistochrone();
  const auto script =
      gnuplot_script(solved.solution, solved.problem, {.title = "brach", .output = "out.svg"});
  EXPECT_NE(script.find("set terminal svg"), std::string::npos);
  EXPECT_NE(script.find("set output 'out.svg'"), std::string::npos);
  EXPECT_NE(script.find("set multiplot layout 2,2 title \"brach\\ndots: values at the control "
                        "knots; dashed: bounds\"\n"),
            std::string::npos);
  EXPECT_EQ(count(script, "\nplot "), 4) << "x, y, v, theta";
  for (const auto* name : {"'x'", "'y'", "'v'", "'theta"}) {
    EXPECT_NE(script.find("set title " + std::string(name)), std::string::npos) << name;
  }
  EXPECT_NE(script.find("$knots0 using 1:2 with points"), std::string::npos);
  // The trajectory block: a header comment and one line per output point.
  const auto begin = script.find("$trajectory << EOD\n");
  const auto end = script.find("EOD\n", begin + 20);
  ASSERT_NE(begin, std::string::npos);
  const auto block = script.substr(begin, end - begin);
  EXPECT_EQ(count(block, "\n"), static_cast<int>(solved.solution.trajectory.time.size()) + 2)
      << "the opening line, the header comment and one line per point";
  // θ's bounds ±2π lie far beyond its values: named in the title, not drawn.
  EXPECT_NE(script.find("-6.28319 <= theta <= 6.28319"), std::string::npos);
  EXPECT_EQ(count(script, " with lines dt 2"), 0);
}

TEST(GnuplotScript, NearBoundsAreDrawnAndConstantControlsAsSteps) {
  auto problem = examples::make_brachistochrone(
      {.constrained = false, .knots = 11, .order = control::Interpolation::kConstant});
  auto options = examples::brachistochrone_options();
  options.output_points = 21;
  const auto solution = ocp::solve(problem, options);
  ASSERT_TRUE(solution.converged()) << solution.message;
  // A problem of the same shape with bounds near the values (y reaches ~0.57 and θ spans
  // about [0, 1.6]): the plot takes its bounds from here.
  ocp::Problem shaped;
  shaped.add_state("x", {.initial = 0.0, .final = 1.0});
  shaped.add_state("y", {.initial = 0.0, .upper = 0.6});
  shaped.add_state("v", {.initial = 0.0});
  shaped.add_control(
      "theta",
      {.lower = -1.0, .upper = 2.0, .knots = 11, .order = control::Interpolation::kConstant});
  const auto script = gnuplot_script(
      solution, shaped, {.title = "c", .output = "o.png", .format = PlotFormat::kPng});
  EXPECT_NE(script.find("set terminal pngcairo"), std::string::npos);
  EXPECT_NE(script.find("set multiplot layout 2,2"), std::string::npos);
  EXPECT_NE(script.find("0.6 with lines dt 2"), std::string::npos) << "y <= 0.6 drawn";
  EXPECT_NE(script.find("with steps"), std::string::npos) << "piecewise-constant θ";
  EXPECT_EQ(count(script, " with lines dt 2"), 3) << "y's upper bound and both of θ's";
}

TEST(GnuplotScript, RejectsASolutionOfAnotherProblem) {
  const auto& solved = testing::solved_brachistochrone();
  ocp::Problem other;
  other.add_state("w", {.initial = 0.0});
  EXPECT_THROW(gnuplot_script(solved.solution, other, {}), InvalidArgument);
}

TEST(PlotFormat, ByExtension) {
  EXPECT_EQ(plot_format_of("a/b.svg"), PlotFormat::kSvg);
  EXPECT_EQ(plot_format_of("b.PNG"), PlotFormat::kPng);
  EXPECT_THROW(plot_format_of("b.pdf"), InvalidArgument);
  EXPECT_THROW(plot_format_of("b"), InvalidArgument);
}

class RenderPlot : public ::testing::Test {
 protected:
  void SetUp() override { folder_ = tomp::testing::fresh_scratch_folder("tomp_render_plot"); }
  void TearDown() override { fs::remove_all(folder_); }
  fs::path folder_;
};

TEST_F(RenderPlot, WritesAnSvgThroughGnuplot) {
  if (!find_gnuplot()) {
    GTEST_SKIP() << "gnuplot is not installed";
  }
  const auto& solved = testing::solved_brachistochrone();
  const auto output = folder_ / "brach.svg";
  render_plot(solved.solution, solved.problem, {.title = "brach", .output = output});
  std::ifstream in(output);
  const std::string content((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(content.find("<svg"), std::string::npos);
  EXPECT_NE(content.find("</svg>"), std::string::npos);
  EXPECT_EQ(std::distance(fs::directory_iterator(folder_), fs::directory_iterator{}), 1)
      << "no temporary script or image left";
}

TEST_F(RenderPlot, MissingGnuplotIsAClearError) {
  const char* old_path = std::getenv("PATH");
  const std::string saved = old_path != nullptr ? old_path : "";
  ::setenv("PATH", folder_.c_str(), 1);
  EXPECT_FALSE(find_gnuplot().has_value());
  const auto& solved = testing::solved_brachistochrone();
  try {
    render_plot(solved.solution, solved.problem, {.title = "", .output = folder_ / "x.svg"});
    ADD_FAILURE() << "no exception";
  } catch (const FileError& e) {
    EXPECT_NE(std::string(e.what()).find("gnuplot not found"), std::string::npos) << e.what();
  }
  ::setenv("PATH", saved.c_str(), 1);
  EXPECT_FALSE(fs::exists(folder_ / "x.svg"));
}

}  // namespace
}  // namespace tomp::io
