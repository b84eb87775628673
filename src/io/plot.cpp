// SPDX-License-Identifier: Apache-2.0
// gnuplot scripts for optimal-control results and their rendering. The data travel inside the
// script as gnuplot data blocks ($name << EOD), so one file reproduces the plot.
#include "tomp/io/plot.hpp"

#include <fmt/format.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <string_view>

#include "tomp/error.hpp"
#include "tomp/io/atomic_file.hpp"

namespace tomp::io {
namespace {

// Colours of the panels (curve) and of the bound lines.
constexpr std::string_view kCurveColour = "#1f5fa8";
constexpr std::string_view kKnotColour = "#c0392b";
constexpr std::string_view kBoundColour = "#7f7f7f";

/// A single-quoted gnuplot string (a quote inside is doubled).
std::string gnuplot_string(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    out += c;
    if (c == '\'') {
      out += '\'';
    }
  }
  out += '\'';
  return out;
}

/// A double-quoted gnuplot string, where "\n" breaks the line (used for the title).
std::string gnuplot_lines(std::string_view text) {
  std::string out = "\"";
  for (const char c : text) {
    if (c == '\n') {
      out += "\\n";
    } else {
      if (c == '"' || c == '\\') {
        out += '\\';
      }
      out += c;
    }
  }
  out += '"';
  return out;
}

/// A single-quoted shell word.
std::string shell_quoted(std::string_view text) {
  std::string out = "'";
  for (const char c : text) {
    if (c == '\'') {
      out += "'\\''";
    } else {
      out += c;
    }
  }
  out += '\'';
  return out;
}

std::string data_number(double value) {
  return std::isfinite(value) ? fmt::format("{}", value) : std::string("NaN");
}

/// Linear interpolation of row i of values (columns at times) at time t.
double interpolate(const std::vector<double>& times,
                   const Eigen::MatrixXd& values,
                   Eigen::Index i,
                   double t) {
  const auto it = std::lower_bound(times.begin(), times.end(), t);
  if (it == times.begin()) {
    return values(i, 0);
  }
  if (it == times.end()) {
    return values(i, values.cols() - 1);
  }
  const auto k = static_cast<Eigen::Index>(it - times.begin());
  const double t0 = times[static_cast<std::size_t>(k - 1)];
  const double t1 = times[static_cast<std::size_t>(k)];
  const double w = t1 > t0 ? (t - t0) / (t1 - t0) : 1.0;
  return (1.0 - w) * values(i, k - 1) + w * values(i, k);
}

/// One panel: a variable over time with its bounds.
struct Panel {
  std::string name;
  int column = 0;  ///< data column in $trajectory (1 is t)
  double lower = -std::numeric_limits<double>::infinity();
  double upper = std::numeric_limits<double>::infinity();
  bool is_control = false;
  bool steps = false;       ///< piecewise-constant control: draw as steps
  std::string knots_block;  ///< the control's knot data block
  double data_min = 0.0;
  double data_max = 0.0;
};

std::string bounds_text(const Panel& panel) {
  const bool has_lower = std::isfinite(panel.lower);
  const bool has_upper = std::isfinite(panel.upper);
  if (has_lower && has_upper) {
    return fmt::format("  ({:.6g} <= {} <= {:.6g})", panel.lower, panel.name, panel.upper);
  }
  if (has_lower) {
    return fmt::format("  ({} >= {:.6g})", panel.name, panel.lower);
  }
  if (has_upper) {
    return fmt::format("  ({} <= {:.6g})", panel.name, panel.upper);
  }
  return {};
}

/// A bound is drawn when it lies within one data span of the values, so that a far bound
/// (θ within ±2π for a control that moves by 1) does not flatten the curve.
bool drawn(double bound, const Panel& panel) {
  if (!std::isfinite(bound)) {
    return false;
  }
  const double span =
      std::max(panel.data_max - panel.data_min, 1e-3 * std::max(1.0, std::abs(panel.data_max)));
  return bound >= panel.data_min - span && bound <= panel.data_max + span;
}

std::string panel_plot(const Panel& panel, bool with_marks) {
  std::string out = fmt::format("set title {}\nset ylabel {}\n",
                                gnuplot_string(panel.name + bounds_text(panel)),
                                gnuplot_string(panel.name));
  std::vector<std::string> items;
  items.push_back(fmt::format("$trajectory using 1:{} with {} lw 2 lc rgb '{}' notitle",
                              panel.column,
                              panel.steps ? "steps" : "lines",
                              kCurveColour));
  if (panel.is_control) {
    items.push_back(fmt::format("{} using 1:2 with points pt 7 ps 0.6 lc rgb '{}' notitle",
                                panel.knots_block,
                                kKnotColour));
  } else if (with_marks) {
    items.push_back(
        fmt::format("$marks using 1:{} with points pt 7 ps 0.45 lc rgb '{}' title 'at the knots'",
                    panel.column,
                    kCurveColour));
  }
  for (const double bound : {panel.lower, panel.upper}) {
    if (drawn(bound, panel)) {
      items.push_back(fmt::format(
          "{} with lines dt 2 lw 1.5 lc rgb '{}' notitle", data_number(bound), kBoundColour));
    }
  }
  out += "plot ";
  for (std::size_t i = 0; i < items.size(); ++i) {
    out += items[i];
    out += i + 1 < items.size() ? ", \\\n     " : "\n";
  }
  return out;
}

}  // namespace

PlotFormat plot_format_of(const std::filesystem::path& output) {
  std::string extension = output.extension().string();
  std::transform(extension.begin(), extension.end(), extension.begin(), [](unsigned char c) {
    return static_cast<char>(std::tolower(c));
  });
  if (extension == ".svg") {
    return PlotFormat::kSvg;
  }
  if (extension == ".png") {
    return PlotFormat::kPng;
  }
  throw InvalidArgument(fmt::format(
      "--plot {}: unknown image format '{}' (use .svg or .png)", output.string(), extension));
}

std::string gnuplot_script(const ocp::Solution& solution,
                           const ocp::Problem& problem,
                           const PlotOptions& options) {
  const auto& trajectory = solution.trajectory;
  const auto num_states = trajectory.states.rows();
  const auto num_controls = trajectory.controls.rows();
  const auto points = static_cast<Eigen::Index>(trajectory.time.size());
  if (points < 2 || static_cast<std::size_t>(num_states) != problem.states().size() ||
      static_cast<std::size_t>(num_controls) != problem.controls().size() ||
      solution.controls.size() != problem.controls().size()) {
    throw InvalidArgument(
        "gnuplot_script: the solution's trajectory does not belong to the problem (or has "
        "fewer than 2 points)");
  }

  std::vector<Panel> panels;
  for (Eigen::Index i = 0; i < num_states; ++i) {
    const auto& state = problem.states()[static_cast<std::size_t>(i)];
    Panel panel;
    panel.name = state.name;
    panel.column = static_cast<int>(2 + i);
    panel.lower = state.options.lower;
    panel.upper = state.options.upper;
    panel.data_min = trajectory.states.row(i).minCoeff();
    panel.data_max = trajectory.states.row(i).maxCoeff();
    panels.push_back(std::move(panel));
  }
  for (Eigen::Index i = 0; i < num_controls; ++i) {
    const auto& control = problem.controls()[static_cast<std::size_t>(i)];
    Panel panel;
    panel.name = control.name;
    panel.column = static_cast<int>(2 + num_states + i);
    panel.lower = control.options.lower;
    panel.upper = control.options.upper;
    panel.is_control = true;
    panel.steps = control.options.order == control::Interpolation::kConstant;
    panel.knots_block = fmt::format("$knots{}", i);
    panel.data_min = trajectory.controls.row(i).minCoeff();
    panel.data_max = trajectory.controls.row(i).maxCoeff();
    panels.push_back(std::move(panel));
  }
  const int num_panels = static_cast<int>(panels.size());
  if (num_panels == 0) {
    throw InvalidArgument("gnuplot_script: nothing to plot (no states and no controls)");
  }
  const int columns = num_panels >= 4 ? 2 : 1;
  const int rows = (num_panels + columns - 1) / columns;

  std::string out = "# tomp: states and controls over time (gnuplot script with inline data)\n";
  out += fmt::format("# {}\n", options.title);
  const int width = columns * options.panel_width;
  const int height = rows * options.panel_height + 40;
  if (options.format == PlotFormat::kSvg) {
    out += fmt::format(
        "set terminal svg size {},{} noenhanced font 'sans,11' background rgb 'white'\n",
        width,
        height);
  } else {
    out += fmt::format(
        "set terminal pngcairo size {},{} noenhanced font 'sans,10' background rgb 'white'\n",
        width,
        height);
  }
  out += fmt::format("set output {}\n", gnuplot_string(options.output.string()));

  // The trajectory: t, states, controls.
  out += "$trajectory << EOD\n# t";
  for (const auto& panel : panels) {
    out += ' ';
    out += panel.name;
  }
  out += "\n";
  for (Eigen::Index k = 0; k < points; ++k) {
    out += data_number(trajectory.time[static_cast<std::size_t>(k)]);
    for (Eigen::Index i = 0; i < num_states; ++i) {
      out += ' ';
      out += data_number(trajectory.states(i, k));
    }
    for (Eigen::Index i = 0; i < num_controls; ++i) {
      out += ' ';
      out += data_number(trajectory.controls(i, k));
    }
    out += "\n";
  }
  out += "EOD\n";

  // The knots of each control, and the states at the knot times of all controls.
  std::vector<double> knot_times;
  for (std::size_t c = 0; c < solution.controls.size(); ++c) {
    const auto& control = solution.controls[c];
    out += fmt::format("$knots{} << EOD\n# t {}\n", c, control.name);
    for (std::size_t j = 0; j < control.knot_times.size() && j < control.values.size(); ++j) {
      out += fmt::format(
          "{} {}\n", data_number(control.knot_times[j]), data_number(control.values[j]));
      knot_times.push_back(control.knot_times[j]);
    }
    out += "EOD\n";
  }
  std::sort(knot_times.begin(), knot_times.end());
  knot_times.erase(std::unique(knot_times.begin(), knot_times.end()), knot_times.end());
  const bool with_marks = !knot_times.empty() && num_states > 0;
  if (with_marks) {
    out += "$marks << EOD\n";
    for (const double t : knot_times) {
      out += data_number(t);
      for (Eigen::Index i = 0; i < num_states; ++i) {
        out += ' ';
        out += data_number(interpolate(trajectory.time, trajectory.states, i, t));
      }
      out += "\n";
    }
    out += "EOD\n";
  }

  // No keys (they would cover the curves); the title says what the marks mean.
  const std::string legend = "dots: values at the control knots; dashed: bounds";
  out += fmt::format("set multiplot layout {},{} title {}\n",
                     rows,
                     columns,
                     gnuplot_lines(options.title.empty() ? legend : options.title + "\n" + legend));
  // A margin above and below, so that a bound at the extreme value is not hidden by the frame.
  out += "set grid\nunset key\nset xlabel 't'\nset offsets graph 0, 0, 0.06, 0.06\n";
  out += fmt::format("set xrange [{}:{}]\n",
                     data_number(trajectory.time.front()),
                     data_number(trajectory.time.back()));
  for (const auto& panel : panels) {
    out += panel_plot(panel, with_marks);
  }
  out += "unset multiplot\nset output\n";
  return out;
}

std::optional<std::filesystem::path> find_gnuplot() {
  const char* path = std::getenv("PATH");
  if (path == nullptr) {
    return std::nullopt;
  }
  std::string_view rest(path);
  while (true) {
    const auto colon = rest.find(':');
    const auto folder = rest.substr(0, colon);
    const auto candidate =
        std::filesystem::path(folder.empty() ? "." : std::string(folder)) / "gnuplot";
    if (::access(candidate.c_str(), X_OK) == 0 && !std::filesystem::is_directory(candidate)) {
      return candidate;
    }
    if (colon == std::string_view::npos) {
      return std::nullopt;
    }
    rest.remove_prefix(colon + 1);
  }
}

void render_plot(const ocp::Solution& solution,
                 const ocp::Problem& problem,
                 const PlotOptions& options) {
  const auto gnuplot = find_gnuplot();
  if (!gnuplot) {
    throw FileError(
        fmt::format("cannot plot '{}': gnuplot not found on PATH (install gnuplot-nox, see "
                    "scripts/install-deps.sh)",
                    options.output.string()));
  }
  PlotOptions temporary = options;
  temporary.output = temporary_path_for(options.output);
  const auto script_path = temporary_path_for(options.output.string() + ".gp");
  write_file_atomically(script_path, gnuplot_script(solution, problem, temporary));
  const std::string command =
      shell_quoted(gnuplot->string()) + " " + shell_quoted(script_path.string());
  const int status = std::system(command.c_str());
  std::filesystem::remove(script_path);
  std::error_code error;
  const bool produced = std::filesystem::file_size(temporary.output, error) > 0 && !error;
  if (status == -1 || !WIFEXITED(status) || WEXITSTATUS(status) != 0 || !produced) {
    std::filesystem::remove(temporary.output, error);
    throw FileError(fmt::format("cannot plot '{}': gnuplot failed (exit status {})",
                                options.output.string(),
                                status == -1 || !WIFEXITED(status) ? -1 : WEXITSTATUS(status)));
  }
  replace_file(temporary.output, options.output);
}

}  // namespace tomp::io
