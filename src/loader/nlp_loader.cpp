// SPDX-License-Identifier: Apache-2.0
// Static NLP files: [variables] [objective] [[constraints]] become one tape with the outputs
// (f, c_1, ..., c_m) in NlpProblem's row order (equalities first, then inequalities c >= 0),
// turned into an NlpProblem with exact gradients by nlp::make_ad_problem.
#include <fmt/format.h>

#include "loaders.hpp"
#include "tomp/nlp/ad_problem.hpp"

namespace tomp::loader::detail {

namespace {

/// The NLP model over a tape with inputs x and outputs (f, c).
struct NlpTape {
  std::shared_ptr<const model::Tape> tape;
  // Work for the outputs; one per call (no allocation for small problems beyond the vector).
  template <class T>
  T operator()(const Eigen::Matrix<T, Eigen::Dynamic, 1>& x,
               Eigen::Matrix<T, Eigen::Dynamic, 1>& c) const {
    thread_local std::vector<T> out;
    out.resize(static_cast<std::size_t>(tape->num_outputs()));
    tape->evaluate<T>([&](int i) -> const T& { return x[i]; }, out.data());
    for (Eigen::Index i = 0; i < c.size(); ++i) c[i] = out[static_cast<std::size_t>(i) + 1];
    return out[0];
  }
};

}  // namespace

NlpFile load_nlp(Source& source, const toml::table& root) {
  check_keys(source,
             "",
             root,
             {"title",
              "constants",
              "options",
              "reference",
              "variables",
              "objective",
              "constraints",
              "definitions"});
  Names names;
  const toml::table* variables = table_at(source, root, "variables", "variables");
  for (const auto& [name, node] : ordered(*variables)) {
    names.declare(source, join_key("variables", name), name, Role::kVariable, false, node);
  }
  if (names.num_variables == 0) fail(source, "variables", "an NLP file needs variables", variables);
  declare_definitions(source, names, table_at(source, root, "definitions", "definitions"), false);
  evaluate_constants(source, names, table_at(source, root, "constants", "constants"));

  NlpFile file;
  file.options.max_iterations = 200;
  bool exact = true;
  read_options(
      source,
      table_at(source, root, "options", "options"),
      OptionTargets{
          .nlp = &file.options, .nlp_exact_gradients = &exact, .nlp_solver = &file.solver});

  const int n = names.num_variables;
  Eigen::VectorXd lower = Eigen::VectorXd::Constant(n, -std::numeric_limits<double>::infinity());
  Eigen::VectorXd upper = Eigen::VectorXd::Constant(n, std::numeric_limits<double>::infinity());
  file.guess = Eigen::VectorXd::Zero(n);
  int index = 0;
  for (const auto& [name, node] : ordered(*variables)) {
    const std::string key = join_key("variables", name);
    const toml::table* entry = node->as_table();
    if (entry == nullptr) {
      fail(source,
           key,
           fmt::format("expected a table {{ guess, lower, upper }}, got {}", type_name(*node)),
           node);
    }
    check_keys(source, key, *entry, {"guess", "lower", "upper"});
    if (const toml::node* v = entry->get("guess"))
      file.guess(index) = read_number(source, names, *v, key + ".guess");
    if (const toml::node* v = entry->get("lower"))
      lower(index) = read_number(source, names, *v, key + ".lower");
    if (const toml::node* v = entry->get("upper"))
      upper(index) = read_number(source, names, *v, key + ".upper");
    if (lower(index) > upper(index)) {
      fail(source,
           key,
           fmt::format("lower bound {} exceeds upper bound {}", lower(index), upper(index)),
           node);
    }
    file.variable_names.push_back(name);
    ++index;
  }
  check_definitions(names, Context::kNlp);

  const FileScope scope(names, Context::kNlp, "an NLP file");
  model::TapeBuilder builder(n);

  const toml::table* objective = table_at(source, root, "objective", "objective");
  if (objective == nullptr) fail(source, "objective", "missing table [objective]");
  check_keys(source, "objective", *objective, {"minimize", "maximize"});
  const toml::node* minimize = objective->get("minimize");
  const toml::node* maximize = objective->get("maximize");
  if ((minimize == nullptr) == (maximize == nullptr)) {
    fail(source, "objective", "needs exactly one of 'minimize' and 'maximize'", objective);
  }
  file.maximize = maximize != nullptr;
  const model::Expression* f =
      expression_at(source,
                    names,
                    file.maximize ? *maximize : *minimize,
                    file.maximize ? "objective.maximize" : "objective.minimize");
  model::Value objective_value = builder.compile(*f, scope);
  if (file.maximize) objective_value = builder.apply(model::Op::kNeg, objective_value);
  builder.add_output(objective_value);

  // Rows: equalities (g - equals) first, then inequalities (g - lower, upper - g) >= 0.
  std::vector<std::pair<model::Value, std::string>> equalities, inequalities;
  if (const toml::node* node = root.get("constraints")) {
    const toml::array* array = node->as_array();
    if (array == nullptr) {
      fail(source,
           "constraints",
           fmt::format("expected an array of tables [[constraints]], got {}", type_name(*node)),
           node);
    }
    for (std::size_t i = 0; i < array->size(); ++i) {
      const std::string key = fmt::format("constraints[{}]", i + 1);
      const toml::table* table = array->get(i)->as_table();
      if (table == nullptr) fail(source, key, "expected a table", array->get(i));
      check_keys(source, key, *table, {"expr", "equals", "lower", "upper", "name"});
      const toml::node* expr = table->get("expr");
      if (expr == nullptr) fail(source, key, "missing key 'expr'", table);
      const model::Expression* e = expression_at(source, names, *expr, key + ".expr");
      std::string name = e->text;
      if (const toml::node* v = table->get("name")) name = read_string(source, *v, key + ".name");
      const Bounds bounds = read_bounds(source, names, *table, key, true);
      const model::Value g = builder.compile(*e, scope);
      using model::Op;
      using model::TapeBuilder;
      if (bounds.equals) {
        equalities.emplace_back(builder.apply(Op::kSub, g, TapeBuilder::constant(*bounds.equals)),
                                fmt::format("{} = {}", name, *bounds.equals));
        continue;
      }
      if (std::isfinite(bounds.lower)) {
        inequalities.emplace_back(builder.apply(Op::kSub, g, TapeBuilder::constant(bounds.lower)),
                                  fmt::format("{} >= {}", name, bounds.lower));
      }
      if (std::isfinite(bounds.upper)) {
        inequalities.emplace_back(builder.apply(Op::kSub, TapeBuilder::constant(bounds.upper), g),
                                  fmt::format("{} <= {}", name, bounds.upper));
      }
    }
  }
  if (static_cast<int>(equalities.size()) > n) {
    fail(source,
         "constraints",
         fmt::format("{} equality constraints for {} variables (at most as many as variables)",
                     equalities.size(),
                     n));
  }
  for (const auto& [value, name] : equalities) {
    builder.add_output(value);
    file.constraint_names.push_back(name);
  }
  for (const auto& [value, name] : inequalities) {
    builder.add_output(value);
    file.constraint_names.push_back(name);
  }
  const auto tape = std::make_shared<const model::Tape>(builder.finish());
  file.problem = nlp::make_ad_problem(NlpTape{tape},
                                      {.num_variables = n,
                                       .num_equalities = static_cast<int>(equalities.size()),
                                       .num_inequalities = static_cast<int>(inequalities.size()),
                                       .lower = lower,
                                       .upper = upper});
  if (!exact) file.problem.gradients = nullptr;
  return file;
}

}  // namespace tomp::loader::detail
