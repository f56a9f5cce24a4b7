#include "flexdyn/io/time_function.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <thread>

namespace flexdyn::io {
namespace {

constexpr double kPi = std::numbers::pi;

double eval(const std::string& text, double t) {
  const TimeFunctionParse p = parse_time_function(text);
  EXPECT_TRUE(p.function) << text << ": " << p.error;
  return p.function ? (*p.function)(t) : std::nan("");
}

TEST(TimeFunction, PaperSpinUpAngle) {
  // The spin-up of MODEL_FORMAT.md: 0.4 (t^2/2 + (15/(2 pi))^2 (cos(2 pi t/15) - 1)).
  const std::string text = "0.4*(t^2/2 + (15/(2*pi))^2*(cos(2*pi*t/15)-1))";
  for (double t : {0.0, 1.0, 7.5, 15.0, 20.0}) {
    const double c = 15 / (2 * kPi);
    EXPECT_NEAR(eval(text, t), 0.4 * (t * t / 2 + c * c * (std::cos(2 * kPi * t / 15) - 1)), 1e-13)
        << t;
  }
}

TEST(TimeFunction, ConstantsFunctionsAndOperators) {
  EXPECT_DOUBLE_EQ(eval("log(e)", 0), 1.0);  // natural logarithm
  EXPECT_DOUBLE_EQ(eval("pi", 0), kPi);
  EXPECT_DOUBLE_EQ(eval("2^3 - 1", 0), 7.0);
  EXPECT_DOUBLE_EQ(eval("sqrt(abs(-16)) + exp(0)", 0), 5.0);
  EXPECT_DOUBLE_EQ(eval("min(t, 2) + max(t, 2)", 5), 7.0);
  EXPECT_DOUBLE_EQ(eval("atan(1)*4", 0), kPi);
  EXPECT_DOUBLE_EQ(eval("asin(1) + acos(1) + tan(0)", 0), kPi / 2);
  EXPECT_DOUBLE_EQ(eval("t < 1 ? t : 1", 0.5), 0.5);
  EXPECT_DOUBLE_EQ(eval("t < 1 ? t : 1", 3.0), 1.0);
  EXPECT_DOUBLE_EQ(eval("t >= 2 && t <= 3 ? 1 : 0", 2.5), 1.0);
  EXPECT_DOUBLE_EQ(eval("t >= 2 && t <= 3 ? 1 : 0", 3.5), 0.0);
  EXPECT_DOUBLE_EQ(eval("-t", 2), -2.0);
}

TEST(TimeFunction, PlainNumberIsAConstant) {
  const TimeFunctionParse p = parse_time_function("2.5e-3");
  ASSERT_TRUE(p.function);
  EXPECT_EQ((*p.function)(0), 2.5e-3);
  EXPECT_EQ((*p.function)(100), 2.5e-3);
  EXPECT_EQ(p.function->text(), "2.5e-3");
}

TEST(TimeFunction, KeepsTheTextAndEvaluatesWithoutReparsing) {
  const TimeFunctionParse p = parse_time_function("sin(t)");
  ASSERT_TRUE(p.function);
  EXPECT_EQ(p.function->text(), "sin(t)");
  const model::TimeFunction copy = *p.function;  // copies share the parsed expression
  for (int i = 0; i < 100; ++i) {
    EXPECT_DOUBLE_EQ(copy(0.01 * i), std::sin(0.01 * i));
    EXPECT_DOUBLE_EQ((*p.function)(-0.01 * i), std::sin(-0.01 * i));
  }
}

TEST(TimeFunction, SafeFromTwoThreads) {
  const TimeFunctionParse p = parse_time_function("2*t");
  ASSERT_TRUE(p.function);
  const model::TimeFunction f = *p.function;
  bool ok_a = true, ok_b = true;
  std::thread a([&] {
    for (int i = 0; i < 20000; ++i) ok_a = ok_a && f(i) == 2.0 * i;
  });
  std::thread b([&] {
    for (int i = 0; i < 20000; ++i) ok_b = ok_b && f(-i) == -2.0 * i;
  });
  a.join();
  b.join();
  EXPECT_TRUE(ok_a);
  EXPECT_TRUE(ok_b);
}

TEST(TimeFunction, NonFiniteValueAtZeroIsNotAnError) {
  const TimeFunctionParse p = parse_time_function("1/t");
  ASSERT_TRUE(p.function) << p.error;
  EXPECT_TRUE(std::isinf((*p.function)(0)));
  EXPECT_DOUBLE_EQ((*p.function)(4), 0.25);
}

TEST(TimeFunction, ErrorsCarryTheParserMessage) {
  const TimeFunctionParse unknown = parse_time_function("x + t");
  EXPECT_FALSE(unknown.function);
  EXPECT_NE(unknown.error.find("Unexpected token \"x\""), std::string::npos) << unknown.error;
  const TimeFunctionParse syntax = parse_time_function("sin(t");
  EXPECT_FALSE(syntax.function);
  EXPECT_FALSE(syntax.error.empty());
  EXPECT_EQ(parse_time_function("  ").error, "empty expression");
  EXPECT_FALSE(parse_time_function("\"text\"").function);
  EXPECT_FALSE(parse_time_function("T").function);  // the variable is lower-case t
}

}  // namespace
}  // namespace flexdyn::io
