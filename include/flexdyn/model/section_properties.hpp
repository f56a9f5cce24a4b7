#pragma once
// Section properties derived from an isotropic material and a cross-section shape
// (docs/model_reader.md): area, second moments, torsion constant, Cowper shear factors.
// Section axes: 1 along the beam, 2 and 3 in the cross-section (rectangle width along 2,
// height along 3).

#include <optional>
#include <variant>

#include "flexdyn/model/model.hpp"

namespace flexdyn::model {

struct Material {
  double E = 0.0;            // Young's modulus
  std::optional<double> nu;  // Poisson's ratio; exactly one of nu and G is given
  std::optional<double> G;   // shear modulus
  double rho = 0.0;          // density
};

struct Circle {
  double radius = 0.0;
};
struct Rectangle {
  double width = 0.0;   // along section axis 2
  double height = 0.0;  // along section axis 3
};
struct Tube {
  double outer_radius = 0.0;
  double inner_radius = 0.0;  // 0 <= inner < outer
};
using Shape = std::variant<Circle, Rectangle, Tube>;

/// Geometric properties of a cross-section.
struct ShapeProperties {
  double A = 0.0;   // area
  double I2 = 0.0;  // second moment about section axis 2
  double I3 = 0.0;  // second moment about section axis 3
  double J = 0.0;   // torsion constant (polar moment for circle and tube)
};

/// Circle: A = pi r^2, I2 = I3 = pi r^4/4, J = pi r^4/2. Rectangle (width b, height h):
/// A = b h, I2 = b h^3/12, I3 = h b^3/12, J = rectangle_torsion_constant(b, h).
/// Tube: A = pi (ro^2 - ri^2), I2 = I3 = pi (ro^4 - ri^4)/4, J = I2 + I3.
ShapeProperties shape_properties(const Shape& shape);

/// Saint-Venant torsion constant of a solid rectangle by the exact series (Timoshenko &
/// Goodier, Theory of Elasticity, sec. 109), with a the longer and b the shorter side:
/// J = a b^3 / 3 [1 - (192 / pi^5) (b / a) sum_{n = 1, 3, 5, ...} tanh(n pi a / (2 b)) / n^5].
/// Square: J = 0.1405770 a^4. Summed until the terms fall below double precision.
double rectangle_torsion_constant(double width, double height);

/// Shear modulus: G if given, else E / (2 (1 + nu)).
double shear_modulus(const Material& material);
/// Poisson's ratio: nu if given, else E / (2 G) - 1 (used only for the shear factor).
double poisson_ratio(const Material& material);

/// Cowper's (1966) shear factors: circle 6(1+nu)/(7+6nu), rectangle 10(1+nu)/(12+11nu), tube
/// (hollow circle, m = ri/ro) 6(1+nu)(1+m^2)^2 / ((7+6nu)(1+m^2)^2 + (20+12nu)m^2).
double cowper_shear_factor(const Shape& shape, double nu);

/// The section of a material and shape: EA, GA2 = GA3 = k G A, GJ, EI2, EI3, rhoA = rho A,
/// rhoJ = rho (I2 + I3), rhoI2 = rho I2, rhoI3 = rho I3; k = shear_factor or Cowper's value.
Section derive_section(const Material& material, const Shape& shape,
                       std::optional<double> shear_factor);

}  // namespace flexdyn::model
