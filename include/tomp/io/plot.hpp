// SPDX-License-Identifier: Apache-2.0
// Plots of an optimal-control result in the style of Kraft (1994), Figures 2–5: one panel per
// state and per control over time, the control knots marked, bounds drawn as dashed lines.
// The plot is a gnuplot script with the data inline; render_plot() runs gnuplot on it.
#pragma once

#include <filesystem>
#include <optional>
#include <string>

#include "tomp/ocp/problem.hpp"
#include "tomp/ocp/solution.hpp"

namespace tomp::io {

/// The image format, chosen by the output file's extension.
enum class PlotFormat {
  kSvg,  ///< ".svg": gnuplot's svg terminal
  kPng,  ///< ".png": gnuplot's pngcairo terminal
};

/// The format for an output name (".svg" or ".png", case-insensitive); throws
/// InvalidArgument naming the file for any other extension.
PlotFormat plot_format_of(const std::filesystem::path& output);

/// What to draw and where.
struct PlotOptions {
  std::string title;                     ///< the plot's title (e.g. the problem's title)
  std::filesystem::path output;          ///< the file gnuplot writes (the script's "set output")
  PlotFormat format = PlotFormat::kSvg;  ///< the terminal
  int panel_width = 560;                 ///< pixels per panel column
  int panel_height = 220;                ///< pixels per panel row
};

/// The gnuplot script: the trajectory and the knots as inline data blocks, a multiplot with one
/// panel per state and control (two columns from four panels on). A state or control bound is
/// drawn as a dashed line when it lies within one data span of the plotted values; every finite
/// bound is named in the panel's title. problem supplies the bounds and must be the problem the
/// solution solved.
std::string gnuplot_script(const ocp::Solution& solution,
                           const ocp::Problem& problem,
                           const PlotOptions& options);

/// The gnuplot executable found on PATH, or nothing.
std::optional<std::filesystem::path> find_gnuplot();

/// Renders the plot: runs gnuplot on the script with a temporary output name in the target's
/// folder and renames it onto options.output when gnuplot succeeded. Throws FileError when
/// gnuplot is not installed ("gnuplot not found on PATH ..."), fails, or the file cannot be
/// written; the target is then left as it was.
void render_plot(const ocp::Solution& solution,
                 const ocp::Problem& problem,
                 const PlotOptions& options);

}  // namespace tomp::io
