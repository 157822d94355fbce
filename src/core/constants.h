// Mathematical constants shared by the library (one definition each).
#pragma once

namespace mfgp {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kTwoPi = 2.0 * kPi;
inline constexpr double kLog2Pi = 1.8378770664093454836;  // log(2 pi), in Gaussian densities

}  // namespace mfgp
