#include "flexdyn/solvers/static_solver.hpp"

namespace flexdyn::solvers {

IncrementReport levenberg_marquardt_solve(const system::Structure&, double factor,
                                          const StaticSettings&, system::Poses&) {
  IncrementReport report;
  report.factor = factor;
  report.reason = "levenberg-marquardt is not available yet";
  return report;
}

}  // namespace flexdyn::solvers
