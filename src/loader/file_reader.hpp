// SPDX-License-Identifier: Apache-2.0
// Private helpers of the loader: the TOML access with precise messages (keys in file
// order, unknown keys, types), the names declared by a file, the expression scopes of each
// context of a problem file, and the constants.
#pragma once

#include <toml++/toml.h>

#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tomp/error.hpp"
#include "tomp/loader/problem_file.hpp"
#include "tomp/model/expression.hpp"
#include "tomp/model/tape_builder.hpp"

namespace tomp::loader::detail {

/// The file being read: its name (for messages) and the overrides.
struct Source {
  std::string file;
  std::span<const Override> overrides;
  std::vector<bool> override_used;
};

/// Throws ParseError "<file>: <key>: <message>" (line from node when given).
[[noreturn]] void fail(const Source& source,
                       std::string_view key,
                       std::string_view message,
                       const toml::node* node = nullptr);

/// The entries of a table in the order they appear in the file.
std::vector<std::pair<std::string, const toml::node*>> ordered(const toml::table& table);

/// Fails for the first key of `table` not in `allowed` ("unknown key 'x'").
void check_keys(const Source& source,
                std::string_view key,
                const toml::table& table,
                std::initializer_list<std::string_view> allowed);

/// The table at `key` of `parent`, or nullptr; fails when it is not a table.
const toml::table* table_at(const Source& source,
                            const toml::table& parent,
                            std::string_view name,
                            std::string_view key);

/// A TOML type name for messages ("a string", "an integer", ...).
std::string type_name(const toml::node& node);

/// "a.b" (or "b" when prefix is empty).
std::string join_key(std::string_view prefix, std::string_view name);

/// What a declared name is.
enum class Role { kConstant, kVariable, kState, kControl, kParameter, kDefinition };

/// "constant", "variable", "state", ...
const char* role_name(Role role);

/// A declared name.
struct NameInfo {
  Role role = Role::kConstant;
  int index = -1;                                 ///< position within its role (file order)
  double value = 0.0;                             ///< a constant's value, once evaluated
  bool evaluated = false;                         ///< a constant's value is known
  const model::Expression* expression = nullptr;  ///< a definition's or constant's expression
};

/// Every name the file declares, with the expressions of definitions and constants.
struct Names {
  std::map<std::string, NameInfo, std::less<>> names;
  std::vector<std::unique_ptr<model::Expression>> expressions;  // owned, stable addresses
  int num_states = 0;
  int num_controls = 0;
  int num_parameters = 0;
  int num_variables = 0;
  bool ocp = false;                           ///< an optimal-control file: 't' is time
  std::vector<std::string> definition_order;  ///< [definitions] in file order

  /// Declares a name; fails for a duplicate or reserved name.
  void declare(const Source& source,
               std::string_view key,
               const std::string& name,
               Role role,
               bool t_reserved,
               const toml::node* node);
  const NameInfo* find(std::string_view name) const;
  /// Keeps an expression alive for the life of the loaded problem.
  const model::Expression* keep(model::Expression expression);
};

/// The contexts in which expressions appear.
enum class Context {
  kConstant,    ///< [constants], numbers in tables: constants only
  kNlp,         ///< NLP objective and constraints: variables and constants
  kParameters,  ///< a time: parameters and constants
  kPoint,       ///< dynamics, Lagrange integrand, path constraints, definitions
  kEndpoint,    ///< Mayer term and boundary conditions
};

/// Where bare state names and t point in an endpoint context.
struct EndpointAt {
  enum class Kind { kNone, kInitial, kFinal, kEvent };
  Kind kind = Kind::kNone;
  int event = -1;
};

/// Input layout of endpoint tapes: a, b, z(a), z(b), π, then (τ_k, z(τ_k)) per event k.
struct EndpointLayout {
  int num_states = 0;
  int num_parameters = 0;
  int initial_time() const { return 0; }
  int final_time() const { return 1; }
  int initial_state(int i) const { return 2 + i; }
  int final_state(int i) const { return 2 + num_states + i; }
  int parameter(int i) const { return 2 + 2 * num_states + i; }
  int event_base() const { return 2 + 2 * num_states + num_parameters; }
  int event_time(int k) const { return event_base() + k * (1 + num_states); }
  int event_state(int k, int i) const { return event_time(k) + 1 + i; }
};

/// Registers an interior event for the time `node` of `expression` (a number or an
/// expression of parameters) and returns its index; equal times share one event.
class EventRegistry {
 public:
  virtual ~EventRegistry() = default;
  virtual int event_for(const model::Expression& expression, const model::Node& node) = 0;
};

/// The scope of one context; see model::Scope.
class FileScope : public model::Scope {
 public:
  FileScope(const Names& names,
            Context context,
            std::string description,
            EndpointAt at = {},
            EventRegistry* events = nullptr)
      : names_(names),
        context_(context),
        description_(std::move(description)),
        at_(at),
        events_(events) {}

  model::Symbol lookup(std::string_view name) const override;
  std::optional<model::Value> call(model::TapeBuilder& builder,
                                   const model::Expression& expression,
                                   const model::Node& call) const override;

  /// Number of tape inputs of this context.
  int num_inputs() const;

 private:
  model::Symbol forbidden(std::string reason) const;
  int state_input(int state) const;

  const Names& names_;
  Context context_;
  std::string description_;  // e.g. "the Mayer term", used in messages
  EndpointAt at_;
  EventRegistry* events_;
};

/// Parses the expression of a TOML string value at `key`.
const model::Expression* parse_kept(Source& source,
                                    Names& names,
                                    std::string_view text,
                                    std::string_view key);

/// Evaluates every constant of [constants] (with overrides), in dependency order.
void evaluate_constants(Source& source, Names& names, const toml::table* constants);

/// A number field: a TOML number, or a string holding an expression of constants.
double read_number(Source& source, Names& names, const toml::node& node, std::string_view key);

/// An integer field.
long read_integer(const Source& source, const toml::node& node, std::string_view key);

/// A string field.
std::string read_string(const Source& source, const toml::node& node, std::string_view key);

/// The value of a constant expression (fails when it is not constant).
double constant_value(Source& source, Names& names, const model::Expression& expression);

/// Compiles `expression` in `scope` into a one-output tape.
std::shared_ptr<const model::Tape> compile_one(const model::Expression& expression,
                                               const FileScope& scope);

/// Reads the [options] table and the option overrides into the targets.
struct OptionTargets {
  ocp::SolveOptions* ocp = nullptr;
  nlp::SlsqpOptions* nlp = nullptr;
  bool* nlp_exact_gradients = nullptr;
};
void read_options(Source& source, const toml::table* options, OptionTargets targets);

/// Wraps an InvalidArgument from the ocp/nlp API with the file name.
[[noreturn]] void fail_invalid(const Source& source, const std::exception& error);

}  // namespace tomp::loader::detail
