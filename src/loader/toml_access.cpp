// SPDX-License-Identifier: Apache-2.0
// TOML access of the loader with precise messages (toml_access.hpp).
#include "toml_access.hpp"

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

long read_integer(const Source& source, const toml::node& node, std::string_view key) {
  if (const auto* integer = node.as_integer()) return static_cast<long>(integer->get());
  fail(source, key, fmt::format("expected an integer, got {}", type_name(node)), &node);
}

std::string read_string(const Source& source, const toml::node& node, std::string_view key) {
  if (const auto* string = node.as_string()) return string->get();
  fail(source, key, fmt::format("expected a string, got {}", type_name(node)), &node);
}

}  // namespace tomp::loader::detail
