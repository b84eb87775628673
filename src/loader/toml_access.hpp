// SPDX-License-Identifier: Apache-2.0
// Private helpers of the loader: TOML access with precise messages (keys in file order,
// unknown keys, types) and the file being read.
#pragma once

#include <toml++/toml.h>

#include <exception>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "tomp/error.hpp"
#include "tomp/loader/problem_file.hpp"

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

/// An integer field.
long read_integer(const Source& source, const toml::node& node, std::string_view key);

/// A string field.
std::string read_string(const Source& source, const toml::node& node, std::string_view key);

/// Wraps an InvalidArgument from the ocp/nlp API with the file name.
[[noreturn]] void fail_invalid(const Source& source, const std::exception& error);

}  // namespace tomp::loader::detail
