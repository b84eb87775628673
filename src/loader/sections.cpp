// SPDX-License-Identifier: Apache-2.0
// Pieces shared by both kinds of file: expressions of TOML values, constraint bounds and
// the [definitions] table.
#include <fmt/format.h>

#include "loaders.hpp"

namespace tomp::loader::detail {

const model::Expression* expression_at(Source& source,
                                       Names& names,
                                       const toml::node& node,
                                       std::string_view key) {
  if (const auto* string = node.as_string()) return parse_kept(source, names, string->get(), key);
  if (const auto* number = node.as_floating_point()) {
    return parse_kept(source, names, fmt::format("{}", number->get()), key);
  }
  if (const auto* integer = node.as_integer()) {
    return parse_kept(source, names, fmt::format("{}", integer->get()), key);
  }
  fail(source,
       key,
       fmt::format("expected an expression (a string), got {}", type_name(node)),
       &node);
}

Bounds read_bounds(Source& source,
                   Names& names,
                   const toml::table& table,
                   std::string_view key,
                   bool allow_equals) {
  Bounds bounds;
  const toml::node* equals = table.get("equals");
  const toml::node* lower = table.get("lower");
  const toml::node* upper = table.get("upper");
  if (equals != nullptr) {
    if (lower != nullptr || upper != nullptr) {
      fail(source, key, "give either equals or lower/upper, not both", &table);
    }
    bounds.equals = read_number(source, names, *equals, join_key(key, "equals"));
    return bounds;
  }
  if (lower == nullptr && upper == nullptr) {
    fail(source,
         key,
         allow_equals ? "needs equals, lower or upper" : "needs lower or upper (or both)",
         &table);
  }
  if (lower != nullptr) bounds.lower = read_number(source, names, *lower, join_key(key, "lower"));
  if (upper != nullptr) bounds.upper = read_number(source, names, *upper, join_key(key, "upper"));
  if (bounds.lower > bounds.upper) {
    fail(source,
         key,
         fmt::format("lower bound {} exceeds upper bound {}", bounds.lower, bounds.upper),
         &table);
  }
  return bounds;
}

void declare_definitions(Source& source, Names& names, const toml::table* definitions, bool ocp) {
  if (definitions == nullptr) return;
  for (const auto& [name, node] : ordered(*definitions)) {
    const std::string key = join_key("definitions", name);
    names.declare(source, key, name, Role::kDefinition, ocp, node);
    names.names.find(name)->second.expression = expression_at(source, names, *node, key);
    names.definition_order.push_back(name);
  }
}

void check_definitions(Names& names, Context context) {
  const FileScope scope(names, context, "a definition");
  for (const std::string& name : names.definition_order) {
    model::TapeBuilder builder(scope.num_inputs());
    builder.compile(*names.find(name)->expression, scope);
  }
}

}  // namespace tomp::loader::detail
