#include "flexdyn/model/model.hpp"

namespace flexdyn::model {

TimeFunction TimeFunction::constant(double value) {
  return TimeFunction(std::to_string(value), [value](double) { return value; });
}

}  // namespace flexdyn::model
