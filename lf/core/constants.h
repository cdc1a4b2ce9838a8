// lf/core/constants.h — numeric constants shared by several modules (one definition each, so
// unity builds never see two).
#pragma once

namespace lf {

constexpr double kPi = 3.14159265358979323846;  ///< == Python's math.pi as a double

}  // namespace lf
