// SPDX-License-Identifier: Apache-2.0
// TOML access, declared names, expression scopes and constants of the loader
// (file_reader.hpp).
#include "file_reader.hpp"

#include <fmt/format.h>

#include <algorithm>

namespace tomp::loader::detail {

void fail(const Source& source,
          std::string_view key,
          std::string_view message,
          const toml::node* node) {
  std::string text;
  if (!source.file.empty()) text += fmt::format("{}: ", source.file);
  if (!key.empty()) text += fmt::format("{}: ", key);
  text += message;
  SourceLocation location;
  location.file = source.file;
  location.key = std::string(key);
  if (node != nullptr) {
    location.line = static_cast<int>(node->source().begin.line);
    location.column = static_cast<int>(node->source().begin.column);
  }
  throw ParseError(text, location);
}

void fail_invalid(const Source& source, const std::exception& error) {
  throw InvalidArgument(source.file.empty() ? std::string(error.what())
                                            : fmt::format("{}: {}", source.file, error.what()));
}

std::vector<std::pair<std::string, const toml::node*>> ordered(const toml::table& table) {
  std::vector<std::pair<std::string, const toml::node*>> entries;
  std::vector<std::pair<std::pair<std::size_t, std::size_t>, std::size_t>> order;
  for (const auto& [key, node] : table) {
    order.push_back({{key.source().begin.line, key.source().begin.column}, entries.size()});
    entries.emplace_back(std::string(key.str()), &node);
  }
  std::stable_sort(
      order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<std::pair<std::string, const toml::node*>> result;
  result.reserve(entries.size());
  for (const auto& entry : order) result.push_back(entries[entry.second]);
  return result;
}

std::string join_key(std::string_view prefix, std::string_view name) {
  if (prefix.empty()) return std::string(name);
  return fmt::format("{}.{}", prefix, name);
}

void check_keys(const Source& source,
                std::string_view key,
                const toml::table& table,
                std::initializer_list<std::string_view> allowed) {
  for (const auto& [name, node] : ordered(table)) {
    if (std::find(allowed.begin(), allowed.end(), name) == allowed.end()) {
      std::string list;
      for (const std::string_view a : allowed) {
        list += list.empty() ? "" : ", ";
        list += a;
      }
      fail(source,
           key.empty() ? std::string_view(name) : key,
           key.empty() ? fmt::format("unknown table or key (expected one of: {})", list)
                       : fmt::format("unknown key '{}' (expected one of: {})", name, list),
           node);
    }
  }
}

const toml::table* table_at(const Source& source,
                            const toml::table& parent,
                            std::string_view name,
                            std::string_view key) {
  const toml::node* node = parent.get(name);
  if (node == nullptr) return nullptr;
  const toml::table* table = node->as_table();
  if (table == nullptr) {
    fail(source, key, fmt::format("expected a table, got {}", type_name(*node)), node);
  }
  return table;
}

std::string type_name(const toml::node& node) {
  switch (node.type()) {
    case toml::node_type::table:
      return "a table";
    case toml::node_type::array:
      return "an array";
    case toml::node_type::string:
      return "a string";
    case toml::node_type::integer:
      return "an integer";
    case toml::node_type::floating_point:
      return "a number";
    case toml::node_type::boolean:
      return "a boolean";
    case toml::node_type::date:
    case toml::node_type::time:
    case toml::node_type::date_time:
      return "a date/time";
    default:
      return "nothing";
  }
}

const char* role_name(Role role) {
  switch (role) {
    case Role::kConstant:
      return "constant";
    case Role::kVariable:
      return "variable";
    case Role::kState:
      return "state";
    case Role::kControl:
      return "control";
    case Role::kParameter:
      return "parameter";
    case Role::kDefinition:
      return "definition";
  }
  return "name";
}

namespace {

bool valid_name(std::string_view name) {
  if (name.empty()) return false;
  const auto first = static_cast<unsigned char>(name[0]);
  if (std::isalpha(first) == 0 && name[0] != '_') return false;
  return std::all_of(name.begin(), name.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) != 0 || c == '_';
  });
}

}  // namespace

void Names::declare(const Source& source,
                    std::string_view key,
                    const std::string& name,
                    Role role,
                    bool t_reserved,
                    const toml::node* node) {
  if (!valid_name(name)) {
    fail(source,
         key,
         fmt::format("'{}' is not a valid name (letters, digits and '_', not starting with a "
                     "digit)",
                     name),
         node);
  }
  if (model::is_reserved_name(name) || name == "initial" || name == "final" || name == "at" ||
      (t_reserved && name == "t")) {
    fail(source, key, fmt::format("'{}' is a reserved name", name), node);
  }
  if (const NameInfo* previous = find(name)) {
    fail(source,
         key,
         fmt::format("'{}' is already declared as a {}", name, role_name(previous->role)),
         node);
  }
  NameInfo info{.role = role};
  switch (role) {
    case Role::kVariable:
      info.index = num_variables++;
      break;
    case Role::kState:
      info.index = num_states++;
      break;
    case Role::kControl:
      info.index = num_controls++;
      break;
    case Role::kParameter:
      info.index = num_parameters++;
      break;
    default:
      break;
  }
  names.emplace(name, info);
}

const NameInfo* Names::find(std::string_view name) const {
  const auto it = names.find(name);
  return it == names.end() ? nullptr : &it->second;
}

const model::Expression* Names::keep(model::Expression expression) {
  expressions.push_back(std::make_unique<model::Expression>(std::move(expression)));
  return expressions.back().get();
}

// ---------------------------------------------------------------------------------------
// Scopes

model::Symbol FileScope::forbidden(std::string reason) const {
  return model::Symbol::make_forbidden(std::move(reason));
}

int FileScope::num_inputs() const {
  switch (context_) {
    case Context::kConstant:
      return 0;
    case Context::kNlp:
      return names_.num_variables;
    case Context::kParameters:
      return names_.num_parameters;
    case Context::kPoint:
      return 1 + names_.num_states + names_.num_controls + names_.num_parameters;
    case Context::kEndpoint:
      return EndpointLayout{names_.num_states, names_.num_parameters}.event_base();
  }
  return 0;
}

int FileScope::state_input(int state) const {
  const EndpointLayout layout{names_.num_states, names_.num_parameters};
  switch (at_.kind) {
    case EndpointAt::Kind::kInitial:
      return layout.initial_state(state);
    case EndpointAt::Kind::kFinal:
      return layout.final_state(state);
    case EndpointAt::Kind::kEvent:
      return layout.event_state(at_.event, state);
    case EndpointAt::Kind::kNone:
      break;
  }
  return -1;
}

model::Symbol FileScope::lookup(std::string_view name) const {
  using model::Symbol;
  const auto input = [](int i) { return Symbol::make_input(i); };
  const NameInfo* info = names_.find(name);
  const EndpointLayout layout{names_.num_states, names_.num_parameters};
  if (info == nullptr) {
    if (name != "t" || !names_.ocp) return Symbol{};
    if (context_ == Context::kPoint) return input(0);
    if (context_ == Context::kEndpoint && at_.kind != EndpointAt::Kind::kNone) {
      return input(at_.kind == EndpointAt::Kind::kInitial ? layout.initial_time()
                   : at_.kind == EndpointAt::Kind::kFinal ? layout.final_time()
                                                          : layout.event_time(at_.event));
    }
    return forbidden(fmt::format("time 't' is not allowed in {}", description_));
  }
  const std::string what = fmt::format("{} '{}'", role_name(info->role), name);
  switch (info->role) {
    case Role::kConstant:
      if (info->evaluated) return Symbol::make_constant(info->value);
      return Symbol::make_definition(info->expression);
    case Role::kDefinition:
      if (context_ == Context::kConstant) {
        return forbidden(fmt::format("{} is not allowed in {}", what, description_));
      }
      return Symbol::make_definition(info->expression);
    case Role::kVariable:
      if (context_ == Context::kNlp) return input(info->index);
      break;
    case Role::kState:
      if (context_ == Context::kPoint) return input(1 + info->index);
      if (context_ == Context::kEndpoint) {
        if (at_.kind == EndpointAt::Kind::kNone) {
          return forbidden(fmt::format(
              "{} is not allowed bare in {}: write initial({}), final({}) or at({}, time)",
              what,
              description_,
              name,
              name,
              name));
        }
        return input(state_input(info->index));
      }
      break;
    case Role::kControl:
      if (context_ == Context::kPoint) return input(1 + names_.num_states + info->index);
      break;
    case Role::kParameter:
      if (context_ == Context::kPoint) {
        return input(1 + names_.num_states + names_.num_controls + info->index);
      }
      if (context_ == Context::kEndpoint) return input(layout.parameter(info->index));
      if (context_ == Context::kParameters) return input(info->index);
      break;
  }
  return forbidden(fmt::format("{} is not allowed in {}", what, description_));
}

std::optional<model::Value> FileScope::call(model::TapeBuilder& builder,
                                            const model::Expression& expression,
                                            const model::Node& call) const {
  const std::string& name = call.name;
  if (name != "initial" && name != "final" && name != "at") return std::nullopt;
  if (names_.find(name) != nullptr) return std::nullopt;
  if (context_ != Context::kEndpoint) {
    throw builder.error(expression,
                        call.column,
                        fmt::format("{}() is not allowed in {} (only in the Mayer term and in "
                                    "boundary conditions)",
                                    name,
                                    description_));
  }
  const int arity = name == "at" ? 2 : 1;
  const std::string usage = name == "at" ? "at(state, time)" : fmt::format("{}(state)", name);
  if (static_cast<int>(call.children.size()) != arity) {
    throw builder.error(expression,
                        call.column,
                        fmt::format("'{}' takes {} argument{}, got {}: write {}",
                                    name,
                                    arity,
                                    arity == 1 ? "" : "s",
                                    call.children.size(),
                                    usage));
  }
  const model::Node& state = call.children[0];
  const NameInfo* info = state.kind == model::Node::Kind::kName ? names_.find(state.name) : nullptr;
  if (info == nullptr || info->role != Role::kState) {
    throw builder.error(
        expression,
        state.column,
        fmt::format(
            "the first argument of {}() must be the name of a state: write {}", name, usage));
  }
  const EndpointLayout layout{names_.num_states, names_.num_parameters};
  if (name == "initial") return builder.input(layout.initial_state(info->index));
  if (name == "final") return builder.input(layout.final_state(info->index));
  const int k = events_->event_for(expression, call.children[1]);
  return builder.input(layout.event_state(k, info->index));
}

// ---------------------------------------------------------------------------------------
// Values

const model::Expression* parse_kept(Source& source,
                                    Names& names,
                                    std::string_view text,
                                    std::string_view key) {
  return names.keep(model::parse_expression(text, source.file, key));
}

std::shared_ptr<const model::Tape> compile_one(const model::Expression& expression,
                                               const FileScope& scope) {
  model::TapeBuilder builder(scope.num_inputs());
  builder.add_output(builder.compile(expression, scope));
  return std::make_shared<const model::Tape>(builder.finish());
}

double constant_value(Source& /*source*/, Names& names, const model::Expression& expression) {
  const FileScope scope(names, Context::kConstant, "a constant expression");
  model::TapeBuilder builder(0);
  const model::Value value = builder.compile(expression, scope);
  if (!value.constant) {
    throw model::expression_error(expression, 1, "internal error: not a constant");
  }
  return value.number;
}

void evaluate_constants(Source& source, Names& names, const toml::table* constants) {
  std::vector<std::string> order;
  if (constants != nullptr) {
    for (const auto& [name, node] : ordered(*constants)) {
      const std::string key = join_key("constants", name);
      names.declare(source, key, name, Role::kConstant, true, node);
      NameInfo& info = names.names.find(name)->second;
      std::string text;
      if (const auto* number = node->as_floating_point()) {
        info.value = number->get();
        info.evaluated = true;
      } else if (const auto* integer = node->as_integer()) {
        info.value = static_cast<double>(integer->get());
        info.evaluated = true;
      } else if (const auto* string = node->as_string()) {
        info.expression = parse_kept(source, names, string->get(), key);
      } else {
        fail(source,
             key,
             fmt::format("expected a number or an expression of constants, got {}",
                         type_name(*node)),
             node);
      }
      order.push_back(name);
    }
  }
  // Overrides of constants replace the file's value (and are read as expressions of
  // constants, so --set a=2*g works too).
  for (std::size_t i = 0; i < source.overrides.size(); ++i) {
    const Override& o = source.overrides[i];
    const auto it = names.names.find(o.name);
    if (it == names.names.end() || it->second.role != Role::kConstant) continue;
    it->second.expression = parse_kept(source, names, o.value, fmt::format("--set {}", o.name));
    it->second.evaluated = false;
    source.override_used[i] = true;
  }
  // Constants that are expressions are compiled as definitions of each other: the builder
  // folds them to numbers and reports cycles.
  for (const std::string& name : order) {
    NameInfo& info = names.names.find(name)->second;
    if (info.evaluated) continue;
    info.value = constant_value(source, names, *info.expression);
    info.evaluated = true;
  }
}

double read_number(Source& source, Names& names, const toml::node& node, std::string_view key) {
  if (const auto* number = node.as_floating_point()) return number->get();
  if (const auto* integer = node.as_integer()) return static_cast<double>(integer->get());
  if (const auto* string = node.as_string()) {
    const model::Expression* expression = parse_kept(source, names, string->get(), key);
    return constant_value(source, names, *expression);
  }
  fail(source,
       key,
       fmt::format("expected a number or an expression of constants, got {}", type_name(node)),
       &node);
}

long read_integer(const Source& source, const toml::node& node, std::string_view key) {
  if (const auto* integer = node.as_integer()) return static_cast<long>(integer->get());
  fail(source, key, fmt::format("expected an integer, got {}", type_name(node)), &node);
}

std::string read_string(const Source& source, const toml::node& node, std::string_view key) {
  if (const auto* string = node.as_string()) return string->get();
  fail(source, key, fmt::format("expected a string, got {}", type_name(node)), &node);
}

}  // namespace tomp::loader::detail
