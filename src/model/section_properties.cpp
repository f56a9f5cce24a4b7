#include "flexdyn/model/section_properties.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace flexdyn::model {
namespace {

constexpr double kPi = std::numbers::pi;

template <class... F>
struct Overloaded : F... {
  using F::operator()...;
};
template <class... F>
Overloaded(F...) -> Overloaded<F...>;

}  // namespace

double rectangle_torsion_constant(double width, double height) {
  const double a = std::max(width, height);
  const double b = std::min(width, height);
  // Series of Timoshenko & Goodier sec. 109; tanh <= 1 and 1/n^5 make the terms fall fast:
  // after n = 99 they are below 1e-10 of the first, far below the 1 - ... subtraction's
  // rounding, and the loop stops as soon as a term no longer changes the sum.
  double sum = 0.0;
  for (int n = 1; n < 1000; n += 2) {
    const double term = std::tanh(n * kPi * a / (2.0 * b)) / std::pow(n, 5);
    if (sum + term == sum) break;
    sum += term;
  }
  return a * b * b * b / 3.0 * (1.0 - 192.0 / std::pow(kPi, 5) * (b / a) * sum);
}

ShapeProperties shape_properties(const Shape& shape) {
  return std::visit(Overloaded{
                        [](const Circle& c) {
                          const double r2 = c.radius * c.radius;
                          const double i = kPi * r2 * r2 / 4.0;
                          return ShapeProperties{kPi * r2, i, i, 2.0 * i};
                        },
                        [](const Rectangle& r) {
                          const double b = r.width;
                          const double h = r.height;
                          return ShapeProperties{b * h, b * h * h * h / 12.0, h * b * b * b / 12.0,
                                                 rectangle_torsion_constant(b, h)};
                        },
                        [](const Tube& t) {
                          const double ro2 = t.outer_radius * t.outer_radius;
                          const double ri2 = t.inner_radius * t.inner_radius;
                          const double i = kPi * (ro2 * ro2 - ri2 * ri2) / 4.0;
                          return ShapeProperties{kPi * (ro2 - ri2), i, i, 2.0 * i};
                        },
                    },
                    shape);
}

double shear_modulus(const Material& material) {
  if (material.G) return *material.G;
  return material.E / (2.0 * (1.0 + material.nu.value_or(0.0)));
}

double poisson_ratio(const Material& material) {
  if (material.nu) return *material.nu;
  if (material.G) return material.E / (2.0 * *material.G) - 1.0;
  return 0.0;
}

double cowper_shear_factor(const Shape& shape, double nu) {
  return std::visit(Overloaded{
                        [nu](const Circle&) { return 6.0 * (1.0 + nu) / (7.0 + 6.0 * nu); },
                        [nu](const Rectangle&) { return 10.0 * (1.0 + nu) / (12.0 + 11.0 * nu); },
                        [nu](const Tube& t) {
                          const double m = t.inner_radius / t.outer_radius;
                          const double p = (1.0 + m * m) * (1.0 + m * m);
                          return 6.0 * (1.0 + nu) * p /
                                 ((7.0 + 6.0 * nu) * p + (20.0 + 12.0 * nu) * m * m);
                        },
                    },
                    shape);
}

Section derive_section(const Material& material, const Shape& shape,
                       std::optional<double> shear_factor) {
  const ShapeProperties p = shape_properties(shape);
  const double g = shear_modulus(material);
  const double k = shear_factor.value_or(cowper_shear_factor(shape, poisson_ratio(material)));
  Section s;
  s.EA = material.E * p.A;
  s.GA2 = k * g * p.A;
  s.GA3 = s.GA2;
  s.GJ = g * p.J;
  s.EI2 = material.E * p.I2;
  s.EI3 = material.E * p.I3;
  s.rhoA = material.rho * p.A;
  s.rhoJ = material.rho * (p.I2 + p.I3);
  s.rhoI2 = material.rho * p.I2;
  s.rhoI3 = material.rho * p.I3;
  return s;
}

}  // namespace flexdyn::model
