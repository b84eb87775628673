// SPDX-License-Identifier: Apache-2.0
// The declared names of a file and the expression scope of each context (file_scope.hpp).
#include "file_scope.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cctype>

namespace tomp::loader::detail {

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

std::shared_ptr<const model::Tape> compile_one(const model::Expression& expression,
                                               const FileScope& scope) {
  model::TapeBuilder builder(scope.num_inputs());
  builder.add_output(builder.compile(expression, scope));
  return std::make_shared<const model::Tape>(builder.finish());
}

}  // namespace tomp::loader::detail
