// Gravity, engines and air as effectors; the engine plan is the one the step loop used to hold.
#include "world/physics/effectors.hpp"

#include <algorithm>

#include "world/mars/atmosphere.hpp"
#include "world/mars/constants.hpp"
#include "world/mars/terrain.hpp"
#include "world/mars/wind.hpp"
#include "world/physics/gravity.hpp"
#include "world/vessels/vessel.hpp"

namespace drm1 {

void GravityEffector::accumulate(const EffectorContext&, const RigidState& s, Wrench& w) const {
  w.accel_N += gravity_accel(s.r_N);
}

void EngineEffector::prepare(const EffectorContext& ctx) {
  const Vessel& v = ctx.vessel;
  const double h = ctx.dt_s;
  const auto& tanks = v.tanks();
  force_B_ = Vec3::Zero();
  torque_B_ = Vec3::Zero();
  burn_kg_.assign(tanks.size(), 0.0);
  std::vector<double>& demand = demand_;
  demand.assign(tanks.size(), 0.0);
  auto flow = [](double thrust, double isp) { return isp > 0 ? thrust / (isp * kG0) : 0.0; };
  const auto feeds = [&](const Thruster& t) {
    return t.enabled && t.level > 0.0 && t.tank >= 0 && t.tank < static_cast<int>(tanks.size());
  };
  for (const auto& t : v.thrusters())
    if (feeds(t))
      demand[t.tank] += flow(t.level * t.max_thrust_n * t.thrust_scale, t.isp_s * t.isp_scale) * h;
  const RcsSystem& rcs = v.rcs();
  const Controls& c = v.controls();
  const double rcs_jets =
      2.0 * (c.rcs_rotation.cwiseAbs().sum() + c.rcs_translation.cwiseAbs().sum());
  const bool rcs_on =
      rcs.present && rcs_jets > 0 && rcs.tank >= 0 && rcs.tank < static_cast<int>(tanks.size());
  if (rcs_on) demand[rcs.tank] += flow(rcs_jets * rcs.jet_thrust_n, rcs.isp_s) * h;

  // A tank that cannot feed the whole step scales every consumer down alike.
  std::vector<double>& scale = scale_;
  scale.assign(tanks.size(), 1.0);
  for (std::size_t i = 0; i < tanks.size(); ++i) {
    const double avail = tanks[i].present ? tanks[i].mass_kg : 0.0;
    if (demand[i] > avail) scale[i] = demand[i] > 0 ? avail / demand[i] : 0.0;
    burn_kg_[i] = demand[i] * scale[i];
  }
  for (const auto& t : v.thrusters()) {
    if (!feeds(t)) continue;
    const Vec3 F = t.level * t.max_thrust_n * t.thrust_scale * scale[t.tank] * t.direction_B;
    force_B_ += F;
    torque_B_ += (t.position_B - ctx.mass.com_B).cross(F);
  }
  if (rcs_on) {
    const double s = scale[rcs.tank];
    torque_B_ += s * 2.0 * rcs.jet_thrust_n * c.rcs_rotation.cwiseProduct(rcs.moment_arm_m);
    force_B_ += s * 2.0 * rcs.jet_thrust_n * c.rcs_translation;
  }
}

void EngineEffector::accumulate(const EffectorContext&, const RigidState&, Wrench& w) const {
  w.force_B += force_B_;
  w.torque_B += torque_B_;
}

void EngineEffector::finish(Vessel& v) {
  for (std::size_t i = 0; i < burn_kg_.size() && i < v.tanks().size(); ++i)
    v.tanks()[i].mass_kg = std::max(0.0, v.tanks()[i].mass_kg - burn_kg_[i]);
  burn_kg_.clear();
}

void AeroEffector::prepare(const EffectorContext& ctx) {
  const RigidState& s0 = ctx.vessel.state();
  geo0_ = mars::geo_from_fixed(ctx.frames.position_N_to_P(s0.r_N, ctx.mjd));
  if (ctx.wind.calm()) {
    wind_N_ = Vec3::Zero();  // and no ground height to look up for it
    return;
  }
  const double agl0 = geo0_.alt_m - mars::terrain_elevation_m(geo0_.lon_rad, geo0_.lat_rad);
  wind_N_ = ctx.frames.R_NP(ctx.mjd) * mars::R_PH(geo0_.lon_rad, geo0_.lat_rad) *
            ctx.wind.wind_H(agl0, geo0_.lon_rad, geo0_.lat_rad, ctx.mission_time_s);
}

void AeroEffector::accumulate(const EffectorContext& ctx, const RigidState& s, Wrench& w) const {
  const double alt = s.r_N.norm() - mars::kReferenceRadiusM;
  const mars::AtmosphereSample air = ctx.atmosphere.sample(alt, geo0_.lon_rad, geo0_.lat_rad);
  const Vec3 v_ground_N = mars::velocity_over_ground_N(s.r_N, s.v_N);
  const Vec3 v_air_B = s.q_NB.conjugate() * (v_ground_N - wind_N_);
  AeroInput in;
  in.airspeed_B = v_air_B;
  in.ground_velocity_B = s.q_NB.conjugate() * v_ground_N;
  in.density_kgm3 = air.density_kgm3;
  in.speed_of_sound_mps = air.speed_of_sound_mps;
  in.dynamic_pressure_pa = 0.5 * air.density_kgm3 * v_air_B.squaredNorm();
  in.mach = v_air_B.norm() / std::max(air.speed_of_sound_mps, 1.0);
  in.w_B = s.w_B;
  in.up_B = s.q_NB.conjugate() * s.r_N.normalized();
  in.inertia_B = ctx.mass.inertia_B;
  const AeroForces f = ctx.vessel.aerodynamics(in);
  w.force_B += f.force_B;
  w.torque_B += f.torque_B;
}

}  // namespace drm1
