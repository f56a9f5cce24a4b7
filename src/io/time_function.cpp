#include "flexdyn/io/time_function.hpp"

#include <muParser.h>

#include <memory>
#include <mutex>
#include <numbers>

#include "yaml_access.hpp"

namespace flexdyn::io {
namespace {

/// A parser bound to its variable t. Held by shared_ptr: the parser keeps the address of t,
/// so neither may move. The mutex serialises evaluation (muparser's evaluation stack and the
/// bound t are shared by every copy of the TimeFunction).
struct BoundParser {
  mu::Parser parser;
  double t = 0.0;
  std::mutex mutex;

  double evaluate(double time) {
    const std::lock_guard<std::mutex> lock(mutex);
    t = time;
    try {
      return parser.Eval();
    } catch (const mu::Parser::exception_type&) {
      return std::numeric_limits<double>::quiet_NaN();  // cannot happen after the t = 0 check
    }
  }
};

}  // namespace

TimeFunctionParse parse_time_function(const std::string& text) {
  if (const auto value = detail::parse_number(text)) {
    const double c = *value;
    return {model::TimeFunction(text, [c](double) { return c; }), ""};
  }
  if (text.find_first_not_of(" \t") == std::string::npos) return {std::nullopt, "empty expression"};
  auto bound = std::make_shared<BoundParser>();
  try {
    bound->parser.DefineVar("t", &bound->t);
    bound->parser.DefineConst("pi", std::numbers::pi);
    bound->parser.DefineConst("e", std::numbers::e);
    bound->parser.SetExpr(text);
    bound->t = 0.0;
    bound->parser.Eval();  // parses now: later calls only run the byte code
  } catch (const mu::Parser::exception_type& e) {
    return {std::nullopt, e.GetMsg()};
  }
  return {model::TimeFunction(text, [bound](double t) { return bound->evaluate(t); }), ""};
}

}  // namespace flexdyn::io
