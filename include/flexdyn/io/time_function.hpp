#pragma once
// Time functions of the model file: expressions in `t` parsed once by muparser at load time.

#include <optional>
#include <string>

#include "flexdyn/model/model.hpp"

namespace flexdyn::io {

/// The parsed function, or the parser's message when the text is not a valid expression.
struct TimeFunctionParse {
  std::optional<model::TimeFunction> function;
  std::string error;  // empty on success
};

/// Parses `text` as an expression in the variable `t` with the constants `pi` and `e`, the
/// operators + - * / ^, comparisons, && ||, `c ? a : b`, and the functions sin cos tan asin
/// acos atan exp log (natural) sqrt abs min max (and muparser's other built-ins). A plain number
/// becomes a constant function. The expression is evaluated once at t = 0 so that every error
/// surfaces here; a non-finite value is not an error. The returned function owns its parser
/// (shared by copies, guarded by a mutex) and never parses again.
TimeFunctionParse parse_time_function(const std::string& text);

}  // namespace flexdyn::io
