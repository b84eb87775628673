// SPDX-License-Identifier: Apache-2.0
// Entry points of the loader: TOML parsing (syntax errors with line and column), the common
// sections (title, [reference]), the choice between an NLP and an optimal-control file, and
// the check that every --set override was used.
#include "tomp/loader/problem_file.hpp"

#include <fmt/format.h>

#include <fstream>
#include <sstream>

#include "loaders.hpp"

namespace tomp::loader {

namespace {

SourceLocation file_location(std::string_view file, int line = 0, int column = 0) {
  SourceLocation location;
  location.file = std::string(file);
  location.line = line;
  location.column = column;
  return location;
}

std::optional<Reference> read_reference(detail::Source& source, const toml::table& root) {
  const toml::table* table = detail::table_at(source, root, "reference", "reference");
  if (table == nullptr) return std::nullopt;
  detail::check_keys(source, "reference", *table, {"objective", "tolerance", "note"});
  Reference reference;
  detail::Names none;
  const toml::node* objective = table->get("objective");
  if (objective == nullptr) detail::fail(source, "reference", "missing key 'objective'", table);
  reference.objective = detail::read_number(source, none, *objective, "reference.objective");
  reference.tolerance = 1e-6;
  if (const toml::node* tolerance = table->get("tolerance")) {
    reference.tolerance = detail::read_number(source, none, *tolerance, "reference.tolerance");
    if (!(reference.tolerance >= 0.0)) {
      detail::fail(source, "reference.tolerance", "must not be negative", tolerance);
    }
  }
  if (const toml::node* note = table->get("note")) {
    reference.note = detail::read_string(source, *note, "reference.note");
  }
  return reference;
}

}  // namespace

ProblemFile parse_problem_file(std::string_view toml_text,
                               std::string_view file_name,
                               std::span<const Override> overrides) {
  detail::Source source{.file = std::string(file_name),
                        .overrides = overrides,
                        .override_used = std::vector<bool>(overrides.size(), false)};
  toml::table root;
  try {
    root = toml::parse(toml_text, std::string_view(file_name));
  } catch (const toml::parse_error& error) {
    const auto& begin = error.source().begin;
    throw ParseError(
        fmt::format("{}:{}:{}: TOML syntax error: {}",
                    file_name,
                    begin.line,
                    begin.column,
                    error.description()),
        file_location(file_name, static_cast<int>(begin.line), static_cast<int>(begin.column)));
  }
  ProblemFile result;
  result.path = std::string(file_name);
  if (const toml::node* title = root.get("title")) {
    result.title = detail::read_string(source, *title, "title");
  }
  result.reference = read_reference(source, root);
  const bool nlp = root.get("variables") != nullptr;
  const bool ocp = root.get("states") != nullptr || root.get("dynamics") != nullptr ||
                   root.get("time") != nullptr;
  if (nlp && ocp) {
    detail::fail(source,
                 "variables",
                 "a file is either an NLP ([variables]) or an optimal-control problem ([time], "
                 "[states], [dynamics]), not both");
  }
  if (!nlp && !ocp) {
    detail::fail(source,
                 "",
                 "neither [variables] (a static NLP) nor [time], [states] and [dynamics] (an "
                 "optimal-control problem)");
  }
  if (nlp) {
    result.content = detail::load_nlp(source, root);
  } else {
    result.content = detail::load_ocp(source, root);
  }
  return result;
}

ProblemFile load_problem_file(const std::filesystem::path& path,
                              std::span<const Override> overrides) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ParseError(fmt::format("{}: cannot open the file", path.string()),
                     file_location(path.string()));
  }
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) {
    throw ParseError(fmt::format("{}: cannot read the file", path.string()),
                     file_location(path.string()));
  }
  return parse_problem_file(text.str(), path.string(), overrides);
}

}  // namespace tomp::loader
