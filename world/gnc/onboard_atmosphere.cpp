#include "world/gnc/onboard_atmosphere.hpp"

#include <cmath>
#include <iterator>

namespace drm1 {
namespace {

constexpr double kFirstKnotM = -8000.0;
constexpr double kKnotSpacingM = 2000.0;
// ln(rho / (kg/m^3)) at kFirstKnotM + i * kKnotSpacingM, sampled from the nominal profile.
constexpr double kLnDensity[] = {
    -2.9475,  -3.1990,  -3.4434,  -3.6809,  -3.9120,  -4.1370,  -4.3339,  -4.5125,  -4.6945,
    -4.8801,  -5.0694,  -5.2626,  -5.4792,  -5.6963,  -5.9130,  -6.1155,  -6.3202,  -6.5281,
    -6.7394,  -6.9542,  -7.1865,  -7.4211,  -7.6553,  -7.8893,  -8.1230,  -8.3565,  -8.5896,
    -8.8225,  -9.0552,  -9.2875,  -9.5196,  -9.7514,  -9.9830,  -10.2143, -10.4453, -10.6760,
    -10.9065, -11.1367, -11.3666, -11.5963, -11.8257, -12.0549, -12.2837, -12.5124, -12.7407,
    -12.9688, -13.1966, -13.4242, -13.6515, -13.8785, -14.1053, -14.3319, -14.5581, -14.7841,
    -15.0099, -15.2353, -15.4606, -15.6855, -15.9103, -16.1347, -16.3589, -16.5828, -16.8065,
    -17.0300, -17.2531, -17.4761, -17.6987, -17.9212, -18.1433, -18.3652};
constexpr int kLastInterval = static_cast<int>(std::size(kLnDensity)) - 2;

}  // namespace

double OnboardAtmosphere::density_kgm3(double alt_m) {
  const double k = (alt_m - kFirstKnotM) / kKnotSpacingM;
  // Written so that a NaN height lands in the first interval rather than indexing anywhere.
  const int i = k >= 1.0 ? (k < kLastInterval ? static_cast<int>(k) : kLastInterval) : 0;
  const double f = k - i;
  return std::exp(kLnDensity[i] + f * (kLnDensity[i + 1] - kLnDensity[i]));
}

}  // namespace drm1
