// Dormand-Prince 8(5,3) coast integrator with J2, and a fixed-step RK4 for tests and predictors.
#include "world/physics/propagator.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "world/mars/constants.hpp"
#include "world/physics/gravity.hpp"

namespace drm1 {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kEps = std::numeric_limits<double>::epsilon();
constexpr double kMinRelTol = 1e-14;

KeplerState nan_state() {
  return {Vec3::Constant(kNaN), Vec3::Constant(kNaN)};
}

// Dormand & Prince's 8(5,3) pair as published by Hairer, Norsett & Wanner (DOP853): twelve
// stages, an 8th-order solution, and an error estimate blended from embedded 5th- and 3rd-order
// ones. The step ends at the new 8th-order point, whose field is the next step's first stage
// (FSAL): twelve field evaluations per accepted step. The table was checked against all 200
// order conditions up to order 8. Only the stages of the step itself are kept here; the dense
// output stages are of no use to a coast.
constexpr int kStages = 12;
constexpr double kA[kStages][kStages] = {
    {},
    {5.26001519587677318785587544488e-2},
    {1.97250569845378994544595329183e-2, 5.91751709536136983633785987549e-2},
    {2.95875854768068491816892993775e-2, 0.0, 8.87627564304205475450678981324e-2},
    {2.41365134159266685502369798665e-1, 0.0, -8.84549479328286085344864962717e-1,
     9.24834003261792003115737966543e-1},
    {3.7037037037037037037037037037e-2, 0.0, 0.0, 1.70828608729473871279604482173e-1,
     1.25467687566822425016691814123e-1},
    {3.7109375e-2, 0.0, 0.0, 1.70252211019544039314978060272e-1, 6.02165389804559606850219397283e-2,
     -1.7578125e-2},
    {3.70920001185047927108779319836e-2, 0.0, 0.0, 1.70383925712239993810214054705e-1,
     1.07262030446373284651809199168e-1, -1.53194377486244017527936158236e-2,
     8.27378916381402288758473766002e-3},
    {6.24110958716075717114429577812e-1, 0.0, 0.0, -3.36089262944694129406857109825e0,
     -8.68219346841726006818189891453e-1, 2.75920996994467083049415600797e1,
     2.01540675504778934086186788979e1, -4.34898841810699588477366255144e1},
    {4.77662536438264365890433908527e-1, 0.0, 0.0, -2.48811461997166764192642586468e0,
     -5.90290826836842996371446475743e-1, 2.12300514481811942347288949897e1,
     1.52792336328824235832596922938e1, -3.32882109689848629194453265587e1,
     -2.03312017085086261358222928593e-2},
    {-9.3714243008598732571704021658e-1, 0.0, 0.0, 5.18637242884406370830023853209e0,
     1.09143734899672957818500254654e0, -8.14978701074692612513997267357e0,
     -1.85200656599969598641566180701e1, 2.27394870993505042818970056734e1,
     2.49360555267965238987089396762e0, -3.0467644718982195003823669022e0},
    {2.27331014751653820792359768449e0, 0.0, 0.0, -1.05344954667372501984066689879e1,
     -2.00087205822486249909675718444e0, -1.79589318631187989172765950534e1,
     2.79488845294199600508499808837e1, -2.85899827713502369474065508674e0,
     -8.87285693353062954433549289258e0, 1.23605671757943030647266201528e1,
     6.43392746015763530355970484046e-1},
};
// 8th-order weights.
constexpr double kB[kStages] = {
    5.42937341165687622380535766363e-2,
    0.0,
    0.0,
    0.0,
    0.0,
    4.45031289275240888144113950566e0,
    1.89151789931450038304281599044e0,
    -5.8012039600105847814672114227e0,
    3.1116436695781989440891606237e-1,
    -1.52160949662516078556178806805e-1,
    2.01365400804030348374776537501e-1,
    4.47106157277725905176885569043e-2,
};
// 8th- minus 5th-order weights.
constexpr double kE5[kStages] = {
    0.1312004499419488073250102996e-01,
    0.0,
    0.0,
    0.0,
    0.0,
    -0.1225156446376204440720569753e+01,
    -0.4957589496572501915214079952e+00,
    0.1664377182454986536961530415e+01,
    -0.3503288487499736816886487290e+00,
    0.3341791187130174790297318841e+00,
    0.8192320648511571246570742613e-01,
    -0.2235530786388629525884427845e-01,
};
// Weights of the 3rd-order solution; kB minus these estimates its error.
constexpr double kBhh1 = 0.244094488188976377952755905512e+00;
constexpr double kBhh9 = 0.733846688281611857341361741547e+00;
constexpr double kBhh12 = 0.220588235294117647058823529412e-01;

// Step size control as in DOP853: the error of an order-8 method scales as h^8, so the classic
// controller uses the 1/8 power, with a safety factor and limits on how fast h may change.
constexpr double kSafety = 0.9;
constexpr double kExpo = 1.0 / 8.0;
constexpr double kMinShrink = 0.333;
constexpr double kMaxGrow = 6.0;

}  // namespace

KeplerState propagate_coast(const Vec3& r0, const Vec3& v0, double dt_s,
                            const CoastOptions& options, CoastStats* stats) {
  if (!r0.allFinite() || !v0.allFinite() || !std::isfinite(dt_s)) return nan_state();
  if (dt_s == 0.0) return {r0, v0};
  if (!options.with_j2) {
    if (stats) ++stats->steps;
    return kepler_propagate(r0, v0, dt_s);
  }

  const double direction = dt_s > 0.0 ? 1.0 : -1.0;
  const double duration = std::abs(dt_s);
  // Tighter than this the error estimate is rounding noise and the controller would shrink the
  // step without end.
  const double rtol = std::max(options.rel_tol, kMinRelTol);
  const double atol_r = std::max(options.abs_tol_m, 0.0);
  const double max_step = options.max_step_s > 0.0 ? options.max_step_s : duration;

  Vec3 r = r0, v = v0;
  // Stage velocities and accelerations; stage 0 carries over from the end of the last step.
  std::array<Vec3, kStages> kr, kv;
  kr[0] = v;
  kv[0] = gravity_accel(r, true);
  // Time scale of the orbit, which sets both the velocity tolerance and the first trial step:
  // tol^(1/8) of it is near what the controller settles on for an 8th-order method.
  const double r0n = r0.norm();
  const double time_scale = std::sqrt(r0n * r0n * r0n / mars::kGM);
  const double atol_v = atol_r / time_scale;
  double h = std::min({duration, max_step, time_scale * std::pow(rtol, kExpo)});
  double t = 0.0;  // elapsed, always >= 0; direction gives the sign
  bool rejected_last = false;

  while (t < duration) {
    bool last = false;
    if (t + 1.01 * h >= duration) {
      h = duration - t;
      last = true;
    }
    const double hs = direction * h;
    for (int i = 1; i < kStages; ++i) {
      Vec3 dr = Vec3::Zero(), dv = Vec3::Zero();
      for (int j = 0; j < i; ++j) {
        if (kA[i][j] == 0.0) continue;
        dr += kA[i][j] * kr[j];
        dv += kA[i][j] * kv[j];
      }
      kr[i] = v + hs * dv;
      kv[i] = gravity_accel(r + hs * dr, true);
    }
    Vec3 sum_r = Vec3::Zero(), sum_v = Vec3::Zero();
    Vec3 e5_r = Vec3::Zero(), e5_v = Vec3::Zero();
    for (int i = 0; i < kStages; ++i) {
      if (kB[i] != 0.0) {
        sum_r += kB[i] * kr[i];
        sum_v += kB[i] * kv[i];
      }
      if (kE5[i] != 0.0) {
        e5_r += kE5[i] * kr[i];
        e5_v += kE5[i] * kv[i];
      }
    }
    const Vec3 r_new = r + hs * sum_r;
    const Vec3 v_new = v + hs * sum_v;
    const Vec3 e3_r = sum_r - kBhh1 * kr[0] - kBhh9 * kr[8] - kBhh12 * kr[11];
    const Vec3 e3_v = sum_v - kBhh1 * kv[0] - kBhh9 * kv[8] - kBhh12 * kv[11];

    const double sc_r = atol_r + rtol * std::max(r.norm(), r_new.norm());
    const double sc_v = atol_v + rtol * std::max(v.norm(), v_new.norm());
    const double s5 = e5_r.squaredNorm() / (sc_r * sc_r) + e5_v.squaredNorm() / (sc_v * sc_v);
    const double s3 = e3_r.squaredNorm() / (sc_r * sc_r) + e3_v.squaredNorm() / (sc_v * sc_v);
    // Hairer's blend: behaves like the 5th-order estimate for small steps, while the 3rd-order
    // one keeps it honest when the step is too long for the 5th to be trusted.
    double deno = s5 + 0.01 * s3;
    if (deno <= 0.0) deno = 1.0;
    const double err = h * s5 / std::sqrt(6.0 * deno);
    if (!std::isfinite(err)) return nan_state();

    // A step this short relative to the elapsed time cannot be refined further; taking it keeps
    // the loop finite near a singularity instead of shrinking forever.
    const bool forced = h <= 16.0 * kEps * std::max(t, duration);
    const double fac = std::pow(err, kExpo) / kSafety;
    if (err <= 1.0 || forced) {
      if (stats) ++stats->steps;
      r = r_new;
      v = v_new;
      if (last) break;
      kr[0] = v;
      kv[0] = gravity_accel(r, true);
      t += h;
      double grow = std::clamp(1.0 / fac, kMinShrink, kMaxGrow);
      if (rejected_last) grow = std::min(grow, 1.0);
      h = std::min(h * grow, max_step);
      rejected_last = false;
    } else {
      if (stats) ++stats->rejected;
      h *= std::max(kMinShrink, 1.0 / fac);
      rejected_last = true;
    }
  }
  return {r, v};
}

KeplerState rk4_step(const Vec3& r, const Vec3& v, double h,
                     const std::function<Vec3(const Vec3& r, const Vec3& v)>& accel) {
  const double half = 0.5 * h;
  const Vec3 a1 = accel(r, v);
  const Vec3 v2 = v + half * a1;
  const Vec3 a2 = accel(r + half * v, v2);
  const Vec3 v3 = v + half * a2;
  const Vec3 a3 = accel(r + half * v2, v3);
  const Vec3 v4 = v + h * a3;
  const Vec3 a4 = accel(r + h * v3, v4);
  return {r + (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4),
          v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)};
}

}  // namespace drm1
