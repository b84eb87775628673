// SPDX-License-Identifier: Apache-2.0
// One fuzz case of the expression language: the input's first line is the definition `d`,
// the rest the expression; both are parsed, checked and compiled in a scope with the
// inputs x and y, the constant c and the definition d, and the tape is evaluated on double
// and on Dual<2>. Shared by fuzz/expression_fuzz.cpp (libFuzzer) and the replay test
// tests/fuzz/corpus_test.cpp.
//
// Invariants: only tomp::ParseError or tomp::InvalidArgument may be thrown (an input error);
// the value part of the dual evaluation equals the double evaluation (NaN matches NaN).
// Returns "" when they hold, otherwise what failed.
#pragma once

#include <cmath>
#include <cstdint>
#include <exception>
#include <string>
#include <string_view>
#include <vector>

#include "tomp/ad/dual.hpp"
#include "tomp/error.hpp"
#include "tomp/model/expression.hpp"
#include "tomp/model/tape_builder.hpp"

namespace tomp::fuzz {

namespace detail {

class FuzzScope : public model::Scope {
 public:
  explicit FuzzScope(const model::Expression* definition) : definition_(definition) {}
  model::Symbol lookup(std::string_view name) const override {
    if (name == "x") return model::Symbol::make_input(0);
    if (name == "y") return model::Symbol::make_input(1);
    if (name == "c") return model::Symbol::make_constant(2.5);
    if (name == "d") return model::Symbol::make_definition(definition_);
    if (name == "t") return model::Symbol::make_forbidden("'t' is not allowed here");
    return {};
  }

 private:
  const model::Expression* definition_;
};

inline bool same_value(double a, double b) { return (std::isnan(a) && std::isnan(b)) || a == b; }

}  // namespace detail

inline std::string run_expression_case(const std::uint8_t* data, std::size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const std::size_t newline = text.find('\n');
  const std::string_view definition_text =
      newline == std::string_view::npos ? std::string_view("x*y") : text.substr(0, newline);
  const std::string_view expression_text =
      newline == std::string_view::npos ? text : text.substr(newline + 1);
  try {
    const model::Expression definition = model::parse_expression(definition_text, "", "d");
    const model::Expression expression = model::parse_expression(expression_text, "fuzz", "e");
    (void)model::canonical_text(expression.root);
    const detail::FuzzScope scope(&definition);
    model::TapeBuilder builder(2);
    builder.add_output(builder.compile(expression, scope));
    const model::Tape tape = builder.finish();
    const double inputs[2] = {0.75, -1.25};
    double value = 0.0;
    tape.evaluate<double>([&](int i) { return inputs[i]; }, &value);
    using D = ad::Dual<2>;
    const D dual_inputs[2] = {D::variable(inputs[0], 0), D::variable(inputs[1], 1)};
    D dual;
    tape.evaluate<D>([&](int i) -> const D& { return dual_inputs[i]; }, &dual);
    if (!detail::same_value(value, dual.value())) {
      return "double value " + std::to_string(value) + " differs from the dual value " +
             std::to_string(dual.value());
    }
  } catch (const ParseError&) {
  } catch (const InvalidArgument&) {
  } catch (const std::exception& e) {
    return std::string("unexpected exception: ") + e.what();
  } catch (...) {
    return "unexpected exception of unknown type";
  }
  return "";
}

}  // namespace tomp::fuzz
