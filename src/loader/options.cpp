// SPDX-License-Identifier: Apache-2.0
// The [options] table: one table maps every file key onto a typed field of
// ocp::SolveOptions or nlp::SlsqpOptions, checks its type and range, and serves the help
// text (option_descriptions). `--set NAME=VALUE` goes through the same table.
#include "tomp/ocp/options.hpp"

#include <fmt/format.h>

#include <charconv>
#include <cmath>
#include <functional>
#include <limits>

#include "options.hpp"
#include "tomp/loader/limits.hpp"
#include "tomp/ode/methods.hpp"

namespace tomp::loader {

namespace {

/// A value as read from the file or the command line, already of the option's type.
struct OptionValue {
  double number = 0.0;
  long integer = 0;
  std::string text;
  bool boolean = false;
};

enum class Type { kNumber, kInteger, kString, kBoolean };

const char* type_text(Type type) {
  switch (type) {
    case Type::kNumber:
      return "number";
    case Type::kInteger:
      return "integer";
    case Type::kString:
      return "string";
    case Type::kBoolean:
      return "boolean";
  }
  return "value";
}

/// Sets the option; returns an empty string or the reason the value is rejected.
using Setter = std::function<std::string(const OptionValue&, detail::OptionTargets&)>;

struct Entry {
  OptionDescription description;
  Type type;
  Setter set;
};

std::string positive(double x) {
  return (x > 0.0 && std::isfinite(x)) ? "" : fmt::format("must be positive, got {}", x);
}

std::string at_least(long x, long minimum) {
  return x >= minimum ? "" : fmt::format("must be at least {}, got {}", minimum, x);
}

// A count in [minimum, maximum]; `why` says what the upper limit protects.
std::string in_range(long x, long minimum, long maximum, std::string_view why) {
  if (x < minimum) return at_least(x, minimum);
  if (x > maximum) return fmt::format("{} exceeds the limit of {} ({})", x, maximum, why);
  return "";
}

int to_int(long x) {
  return static_cast<int>(
      std::clamp<long>(x, std::numeric_limits<int>::min(), std::numeric_limits<int>::max()));
}

const std::vector<Entry>& entries() {
  static const std::vector<Entry> table = [] {
    std::vector<Entry> t;
    auto add = [&t](std::string name,
                    Type type,
                    std::string default_value,
                    std::string description,
                    bool ocp,
                    bool nlp,
                    Setter set) {
      t.push_back(Entry{.description = {.name = std::move(name),
                                        .type = type_text(type),
                                        .default_value = std::move(default_value),
                                        .description = std::move(description),
                                        .ocp = ocp,
                                        .nlp = nlp},
                        .type = type,
                        .set = std::move(set)});
    };
    add("tolerance",
        Type::kNumber,
        "1e-6",
        "SLSQP accuracy (ACC): the stopping tolerance",
        true,
        true,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = positive(v.number); !e.empty()) return e;
          if (o.ocp) o.ocp->tolerance = v.number;
          if (o.nlp) o.nlp->accuracy = v.number;
          return std::string();
        });
    add("max_iterations",
        Type::kInteger,
        "200; OCP: max(500, 3 n)",
        "SLSQP iteration limit (ITER); the OCP default grows with the n NLP variables",
        true,
        true,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = at_least(v.integer, 1); !e.empty()) return e;
          if (o.ocp) o.ocp->max_iterations = to_int(v.integer);
          if (o.nlp) o.nlp->max_iterations = to_int(v.integer);
          return std::string();
        });
    add("kkt_tolerance",
        Type::kNumber,
        "1e-4",
        "SLSQP's KKT test: a stop because nothing changes counts as converged only below it",
        true,
        true,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = positive(v.number); !e.empty()) return e;
          if (o.ocp) o.ocp->kkt_tolerance = v.number;
          if (o.nlp) o.nlp->kkt_tolerance = v.number;
          return std::string();
        });
    add("feasibility_tolerance",
        Type::kNumber,
        "1e-6",
        "largest constraint violation accepted at a converged point",
        true,
        true,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = positive(v.number); !e.empty()) return e;
          if (o.ocp) o.ocp->feasibility_tolerance = v.number;
          if (o.nlp) o.nlp->feasibility_tolerance = v.number;
          return std::string();
        });
    add("time_step_ratio",
        Type::kNumber,
        "0.5",
        "trust box on the free times: per iteration a time (or a parameter it depends on) "
        "moves by at most this fraction of its magnitude; 0 = off",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (!(v.number >= 0.0) || !std::isfinite(v.number))
            return fmt::format("must be finite and at least 0 (0: off), got {}", v.number);
          o.ocp->time_step_ratio = v.number;
          return std::string();
        });
    add("derivative_scaling",
        Type::kBoolean,
        "false",
        "scale the objective and the constraint rows by their gradients at the start "
        "(feasibility_tolerance keeps the rows' units)",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          o.ocp->derivative_scaling = v.boolean;
          return std::string();
        });
    add("ode_tolerance",
        Type::kNumber,
        "1e-8",
        "integrator tolerance (rtol = atol)",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = positive(v.number); !e.empty()) return e;
          o.ocp->ode_tolerance = v.number;
          return std::string();
        });
    add("integrator",
        Type::kString,
        "\"dopri5\"",
        "\"rkf45\", \"dopri5\", \"dop853\" or \"rk4\" (fixed steps of rk4_step)",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          try {
            o.ocp->integrator = ode::parse_method(v.text);
          } catch (const InvalidArgument&) {
            return fmt::format(
                R"(unknown integrator "{}" (expected "rkf45", "dopri5", "dop853" or "rk4"))",
                v.text);
          }
          return std::string();
        });
    add("gradients",
        Type::kString,
        "\"exact\"",
        "\"exact\" (dual numbers), \"forward\" (differences, the paper) or \"central\"",
        true,
        true,
        [](const OptionValue& v, detail::OptionTargets& o) {
          ocp::GradientMethod method{};
          try {
            method = ocp::parse_gradient_method(v.text);
          } catch (const InvalidArgument&) {
            return fmt::format(
                R"(unknown gradient method "{}" (expected "exact", "forward" or "central"))",
                v.text);
          }
          if (o.ocp) o.ocp->gradients = method;
          if (o.nlp) {
            *o.nlp_exact_gradients =
                method == ocp::GradientMethod::kExact || method == ocp::GradientMethod::kAutomatic;
            o.nlp->central_differences = method == ocp::GradientMethod::kCentral;
          }
          return std::string();
        });
    add("communication_points",
        Type::kInteger,
        "41",
        "default communication grid size of [[path]] constraints and state bounds",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = in_range(v.integer, 2, kMaxGridPoints, "points of a grid"); !e.empty())
            return e;
          o.ocp->communication_points = to_int(v.integer);
          return std::string();
        });
    add("output_points",
        Type::kInteger,
        "201",
        "trajectory samples in the result",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = in_range(v.integer, 2, kMaxGridPoints, "points of a grid"); !e.empty())
            return e;
          o.ocp->output_points = to_int(v.integer);
          return std::string();
        });
    add("max_memory_mb",
        Type::kNumber,
        "2048",
        "largest estimated SLSQP workspace (MiB) a solve may start with; raise it on a big "
        "machine",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (!(v.number > 0.0)) return fmt::format("must be positive, got {}", v.number);
          o.ocp->max_memory_mb = v.number;
          return std::string();
        });
    add("threads",
        Type::kInteger,
        "1",
        "threads for parallel derivative runs, or for the starts of a multistart",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = in_range(v.integer,
                                1,
                                ocp::SolveOptions::kMaxThreads,
                                "more threads than that only contend for the cores");
              !e.empty())
            return e;
          o.ocp->threads = to_int(v.integer);
          return std::string();
        });
    add("starts",
        Type::kInteger,
        "1",
        "multistart: solves from the guess and N - 1 points spread over the bounds, on "
        "`threads`; returns the best",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = in_range(
                  v.integer, 1, ocp::SolveOptions::kMaxStarts, "each start is a whole solve");
              !e.empty())
            return e;
          o.ocp->starts = to_int(v.integer);
          return std::string();
        });
    add("transcription",
        Type::kString,
        "\"single\"",
        "\"single\" or \"multiple\" shooting",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (v.text == "single" || v.text == "multiple") {
            o.ocp->transcription = ocp::parse_transcription_method(v.text);
            return std::string();
          }
          return fmt::format(R"(unknown transcription "{}" (expected "single" or "multiple"))",
                             v.text);
        });
    add("shooting_segments",
        Type::kInteger,
        "0",
        "multiple shooting's segments: 0 = one per control interval, N = N equal segments",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = in_range(v.integer, 0, kMaxGridPoints, "segments"); !e.empty()) return e;
          o.ocp->shooting_segments = to_int(v.integer);
          return std::string();
        });
    add("nlp_solver",
        Type::kString,
        "\"slsqp\"",
        "\"slsqp\" (ours, dense) or \"ipopt\" (interior point, sparse Jacobian)",
        true,
        true,
        [](const OptionValue& v, detail::OptionTargets& o) {
          nlp::NlpSolver solver{};
          try {
            solver = nlp::parse_nlp_solver(v.text);
          } catch (const InvalidArgument&) {
            return fmt::format(R"(unknown NLP solver "{}" (expected "slsqp" or "ipopt"))", v.text);
          }
          if (!nlp::is_available(solver)) {
            return fmt::format(R"("{}" is not available in this build of tomp)", v.text);
          }
          if (o.ocp != nullptr) o.ocp->nlp_solver = solver;
          if (o.nlp_solver != nullptr) *o.nlp_solver = solver;
          return std::string();
        });
    add("ipopt_print_level",
        Type::kInteger,
        "0",
        "IPOPT's own console output, 0 (silent) .. 12; read with nlp_solver = \"ipopt\"",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = in_range(v.integer, 0, 12, "print level"); !e.empty()) return e;
          o.ocp->ipopt.print_level = to_int(v.integer);
          return std::string();
        });
    add("ipopt_hessian",
        Type::kString,
        "\"exact\"",
        "IPOPT's Hessian of the Lagrangian: \"exact\" (from the exact gradients) or "
        "\"limited_memory\" (quasi-Newton); read with nlp_solver = \"ipopt\"",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          try {
            o.ocp->ipopt.hessian = nlp::parse_ipopt_hessian(v.text);
          } catch (const InvalidArgument&) {
            return fmt::format(
                R"(unknown IPOPT Hessian "{}" (expected "exact" or "limited_memory"))", v.text);
          }
          return std::string();
        });
    add("rk4_step",
        Type::kNumber,
        "1e-3",
        "RK4 step in normalized time s in (0, 1]",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = positive(v.number); !e.empty()) return e;
          if (v.number > 1.0) return fmt::format("must not exceed 1, got {}", v.number);
          o.ocp->rk4_step = v.number;
          return std::string();
        });
    add("max_ode_steps",
        Type::kInteger,
        "200000",
        "integrator step limit per simulation",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = at_least(v.integer, 1); !e.empty()) return e;
          o.ocp->max_ode_steps = v.integer;
          return std::string();
        });
    add("integral_tolerance",
        Type::kNumber,
        "1e-10",
        "bound of the integrated squared violation of method = \"integral\" path constraints",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = positive(v.number); !e.empty()) return e;
          o.ocp->integral_tolerance = v.number;
          return std::string();
        });
    add("check_solution",
        Type::kBoolean,
        "true",
        "re-integrate the solution at a tighter tolerance and check the path constraints on a "
        "finer grid",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          o.ocp->check_solution = v.boolean;
          return std::string();
        });
    add("check_refinement",
        Type::kInteger,
        "10",
        "grid refinement of that check",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = in_range(
                  v.integer, 1, kMaxCheckRefinement, "the check's grids grow by this factor");
              !e.empty())
            return e;
          o.ocp->check_refinement = to_int(v.integer);
          return std::string();
        });
    add("check_derivatives",
        Type::kBoolean,
        "false",
        "compare the gradients with central differences at the guess before the solve",
        true,
        false,
        [](const OptionValue& v, detail::OptionTargets& o) {
          o.ocp->check_derivatives = v.boolean;
          return std::string();
        });
    add("max_line_search_trials",
        Type::kInteger,
        "11",
        "f/c evaluations per line search",
        false,
        true,
        [](const OptionValue& v, detail::OptionTargets& o) {
          if (auto e = at_least(v.integer, 1); !e.empty()) return e;
          o.nlp->max_line_search_trials = to_int(v.integer);
          return std::string();
        });
    return t;
  }();
  return table;
}

const Entry* find_entry(std::string_view name) {
  for (const Entry& e : entries()) {
    if (e.description.name == name) return &e;
  }
  return nullptr;
}

// Converts a TOML value; returns the reason when the type is wrong.
std::string from_node(const toml::node& node, Type type, OptionValue& value) {
  switch (type) {
    case Type::kNumber:
      if (const auto* f = node.as_floating_point()) {
        value.number = f->get();
        return "";
      }
      if (const auto* i = node.as_integer()) {
        value.number = static_cast<double>(i->get());
        return "";
      }
      break;
    case Type::kInteger:
      if (const auto* i = node.as_integer()) {
        value.integer = static_cast<long>(i->get());
        return "";
      }
      break;
    case Type::kString:
      if (const auto* s = node.as_string()) {
        value.text = s->get();
        return "";
      }
      break;
    case Type::kBoolean:
      if (const auto* b = node.as_boolean()) {
        value.boolean = b->get();
        return "";
      }
      break;
  }
  const char* article = type == Type::kInteger ? "an" : "a";
  return fmt::format("expected {} {}, got {}", article, type_text(type), detail::type_name(node));
}

// Converts command-line text; returns the reason when it does not have the type.
std::string from_text(std::string_view text, Type type, OptionValue& value) {
  const char* first = text.data();
  const char* last = text.data() + text.size();
  switch (type) {
    case Type::kNumber: {
      const auto [end, error] = std::from_chars(first, last, value.number);
      if (error == std::errc() && end == last && !text.empty()) return "";
      return fmt::format("expected a number, got '{}'", text);
    }
    case Type::kInteger: {
      const auto [end, error] = std::from_chars(first, last, value.integer);
      if (error == std::errc() && end == last && !text.empty()) return "";
      return fmt::format("expected an integer, got '{}'", text);
    }
    case Type::kString:
      value.text = std::string(text);
      if (value.text.size() >= 2 && value.text.front() == '"' && value.text.back() == '"') {
        value.text = value.text.substr(1, value.text.size() - 2);
      }
      return "";
    case Type::kBoolean:
      if (text == "true" || text == "false") {
        value.boolean = text == "true";
        return "";
      }
      return fmt::format("expected true or false, got '{}'", text);
  }
  return "unknown type";
}

}  // namespace

const std::vector<OptionDescription>& option_descriptions() {
  static const std::vector<OptionDescription> descriptions = [] {
    std::vector<OptionDescription> d;
    for (const Entry& e : entries()) d.push_back(e.description);
    return d;
  }();
  return descriptions;
}

namespace detail {

void read_options(Source& source, const toml::table* options, OptionTargets targets) {
  const bool is_ocp = targets.ocp != nullptr;
  const char* kind = is_ocp ? "optimal-control" : "NLP";
  auto entry_for = [&](std::string_view name, std::string_view key, const toml::node* node) {
    const Entry* entry = find_entry(name);
    if (entry == nullptr) fail(source, key, fmt::format("unknown option '{}'", name), node);
    if ((is_ocp && !entry->description.ocp) || (!is_ocp && !entry->description.nlp)) {
      fail(source, key, fmt::format("option '{}' does not apply to {} files", name, kind), node);
    }
    return entry;
  };
  if (options != nullptr) {
    for (const auto& [name, node] : ordered(*options)) {
      const std::string key = join_key("options", name);
      const Entry* entry = entry_for(name, key, node);
      OptionValue value;
      if (std::string error = from_node(*node, entry->type, value); !error.empty()) {
        fail(source, key, error, node);
      }
      if (std::string error = entry->set(value, targets); !error.empty()) {
        fail(source, key, error, node);
      }
    }
  }
  for (std::size_t i = 0; i < source.overrides.size(); ++i) {
    if (source.override_used[i]) continue;
    const Override& o = source.overrides[i];
    const std::string key = fmt::format("--set {}", o.name);
    if (find_entry(o.name) == nullptr) {
      fail(
          source, key, fmt::format("'{}' is neither a constant of the file nor an option", o.name));
    }
    const Entry* entry = entry_for(o.name, key, nullptr);
    OptionValue value;
    if (std::string error = from_text(o.value, entry->type, value); !error.empty()) {
      fail(source, key, error);
    }
    if (std::string error = entry->set(value, targets); !error.empty()) fail(source, key, error);
    source.override_used[i] = true;
  }
}

}  // namespace detail

}  // namespace tomp::loader
