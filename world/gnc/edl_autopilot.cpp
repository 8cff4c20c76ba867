// Sequencing of the section 10.4 events, from the deorbit burn to touchdown.
#include "world/gnc/edl_autopilot.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "world/gnc/nav_modes.hpp"
#include "world/gnc/powered_descent.hpp"
#include "world/mars/constants.hpp"
#include "world/mars/frames.hpp"
#include "world/mars/terrain.hpp"
#include "world/physics/orbit.hpp"
#include "world/vessels/drm1_edl_figures.hpp"
#include "world/vessels/drm1_lander.hpp"

namespace drm1 {

std::string_view EdlAutopilot::phase_name(Phase p) {
  switch (p) {
    case Phase::Off:
      return "Off";
    case Phase::AwaitBurn:
      return "Deorbit";
    case Phase::DeorbitBurn:
      return "Deorbit burn";
    case Phase::Coast:
      return "Coast";
    case Phase::EntryPrograde:
      return "Entry preparation";
    case Phase::HoldLevel:
      return "Entry (level)";
    case Phase::GuidedEntry:
      return "Entry";
    case Phase::Backflip:
      return "Back-flip";
    case Phase::Parachutes:
      return "Parachutes";
    case Phase::Released:
      return "Powered descent (A: level)";
    case Phase::PoweredDescent:
      return "Powered descent";
    case Phase::Landed:
      return "Landed";
  }
  return "Off";
}

namespace {

// Farthest divert the descent is asked to fly (dispersed runs land from up to ~5 km): beyond it the
// lander lands softly short of the target rather than run out of height trying.
constexpr double kMaxDivertM = 4000.0;
// Heights above the ground between which the lander is let go when the drift brings it over the
// target, about the manual's 4 km (at the floor whatever). The floor leaves the lander, which
// hangs engines-up in the shell, the ~10 s it needs to turn over before its engines light.
constexpr double kReleaseBandTopAglM = 4800.0;
constexpr double kReleaseBandFloorAglM = 3500.0;
// Slower than this the drift has no direction to release along: the manual's 4 km instead.
constexpr double kReleaseMinDriftMps = 2.0;

}  // namespace

EdlAutopilot::EdlAutopilot(Drm1Lander& lander)
    : lander_(lander),
      descent_(std::make_unique<PoweredDescentGuidance>()),
      deorbit_(DeorbitConfig{}) {}
EdlAutopilot::~EdlAutopilot() = default;

double EdlAutopilot::chute_agl_m() const {
  // The range trigger's height once entry guidance flies; the pilot's offset on top.
  const double base = entry_command_ ? entry_command_->chute_agl_m : edl::kNominalChuteAglM;
  return base + chute_offset_m_;
}

KeyResult EdlAutopilot::adjust_chute_altitude(double delta_m) {
  chute_offset_m_ = std::clamp(chute_offset_m_ + delta_m, -4000.0, 4000.0);
  return KeyResult::ok("chute altitude " + std::to_string(static_cast<int>(chute_agl_m())) + " m");
}

KeyResult EdlAutopilot::adjust_descent_rate(double delta_mps) {
  descent_->step_descent_rate(delta_mps > 0 ? 1 : -1);
  return KeyResult::ok("descent rate set " + std::to_string(descent_->descent_rate()) + " m/s");
}

NavState EdlAutopilot::navigate(StepContext& ctx) const {
  // The navigation state: the lander's inertial platform and radar altimeter, which we take to
  // be perfect; the flight software never sees the truth atmosphere, aerodynamics or mass.
  NavState n;
  const RigidState& s = lander_.state();
  const Telemetry& t = lander_.telemetry();
  n.t_s = ctx.world.mission_time_s();
  n.mjd = ctx.world.mjd();
  n.r_N = s.r_N;
  n.v_N = s.v_N;
  n.q_NB = s.q_NB;
  n.w_B = s.w_B;
  n.geo = t.geo;
  n.agl_m = t.agl_m;
  n.v_surface_H = t.v_surface_H;
  n.mass_kg = lander_.flight_computer_mass_properties().mass_kg;
  n.accel_nongrav_B = s.q_NB.conjugate() * t.accel_nongrav_N;
  return n;
}

void EdlAutopilot::event(StepContext& ctx, std::string_view name) {
  ctx.world.emit_event(lander_, name);
}

KeyResult EdlAutopilot::toggle(StepContext& ctx) {
  engaged_ = !engaged_;
  if (!engaged_) {
    lander_.set_group_level(ThrusterGroup::Main, 0.0);
    lander_.set_bank_command(std::nullopt);
    lander_.set_attitude_command(std::nullopt);
    return KeyResult::ok("Landing autopilot off");
  }
  // Pick up the flight where it is.
  nav_ = navigate(ctx);
  if (lander_.landed()) {
    phase_ = Phase::Landed;
  } else if (lander_.aeroshell() == AeroshellState::Released) {
    phase_ = Phase::Released;
  } else if (lander_.chutes_deployed()) {
    phase_ = Phase::Parachutes;
  } else if (lander_.flipped() || lander_.flipping()) {
    phase_ = Phase::Backflip;
  } else if (nav_.geo.alt_m < edl::kTrimReleaseAltM) {
    phase_ = Phase::GuidedEntry;
  } else if (nav_.geo.alt_m < edl::kHoldLevelAltM) {
    phase_ = Phase::HoldLevel;
    lander_.set_nav_mode(NavMode::HoldLevel);
  } else if (nav_.geo.alt_m < edl::kEntryInterfaceAltM) {
    phase_ = Phase::EntryPrograde;
    lander_.set_nav_mode(NavMode::Prograde);
  } else if (deorbit_.active()) {
    phase_ = Phase::AwaitBurn;
  } else if (periapsis_radius(nav_.r_N, nav_.v_N) - mars::kReferenceRadiusM <
             edl::kEntryInterfaceAltM) {
    phase_ = Phase::Coast;
  } else {
    engaged_ = false;
    return KeyResult::refused("press q first: the deorbit program sets the target and the burn");
  }
  return KeyResult::ok("Landing autopilot on");
}

KeyResult EdlAutopilot::activate_deorbit_program(StepContext& ctx) {
  target_ = lander_.ground_target(ctx.world);
  if (!target_)
    return KeyResult::refused(
        "no landing target: set TARGET in the scenario or pick one with w and the arrows");
  if (lander_.landed()) return KeyResult::refused("the lander is on the ground");
  nav_ = navigate(ctx);
  DeorbitEngine engine;
  engine.thrust_n = 0.0;
  for (const auto& t : lander_.thrusters())
    if (t.group == ThrusterGroup::Main) {
      engine.thrust_n += t.max_thrust_n;
      engine.isp_s = t.isp_s;
    }
  deorbit_.set_planning_bank(lander_.deorbit_planning_bank_rad());
  deorbit_.activate(nav_, *target_, ctx.world.frames(), engine);
  lander_.set_hud_page('q');
  return KeyResult::ok("deorbit program on");
}

KeyResult EdlAutopilot::show_entry_hud(StepContext& ctx) {
  if (!target_) target_ = lander_.ground_target(ctx.world);
  lander_.set_hud_page(lander_.hud_page() == 'e' ? 0 : 'e');
  return KeyResult::ok();
}

KeyResult EdlAutopilot::toggle_programme(int n, StepContext&) {
  const bool descent = lander_.aeroshell() == AeroshellState::Released || lander_.chutes_deployed();
  if (!descent) {
    // The manual's entry programmes; switching one by hand hands the downrange and cross-range
    // to them (the predictor-corrector steps back).
    auto& c = entry_.config();
    bool* p = n == 1   ? &c.programme_com
              : n == 2 ? &c.programme_bank
              : n == 3 ? &c.programme_rcs
                       : nullptr;
    if (!p) return KeyResult::refused("programme 4 is a powered-descent programme");
    *p = !*p;
    c.predictor_corrector = !(c.programme_com || c.programme_bank);
    return KeyResult::ok(std::string(n == 1   ? "CoM"
                                     : n == 2 ? "bank"
                                              : "rcs") +
                         (*p ? " on" : " off"));
  }
  if (n < 1 || n > 4) return KeyResult::refused("programmes are 1 to 4");
  // The pilot takes the programmes: the autopilot lets go of the descent.
  auto& p = last_programmes_;
  if (descent_->autopilot()) p[0] = p[1] = p[2] = p[3] = false;
  p[n - 1] = !p[n - 1];
  descent_->set_autopilot(false);
  descent_->set_programmes(p[0], p[1], p[2], p[3]);
  // Built piecewise: GCC 12 warns falsely (-Wrestrict) on the chained form.
  std::string msg = "P";
  msg += std::to_string(n);
  msg += p[n - 1] ? " on" : " off";
  return KeyResult::ok(msg);
}

double EdlAutopilot::max_coast_step_s(double now_s) const {
  double limit = kMaxCoastChunkS;
  if (!deorbit_.active()) return limit;
  const double replan = deorbit_.next_replan_s();
  if (replan > now_s + 1e-6) limit = std::min(limit, replan - now_s);
  if (!deorbit_.status().solved) return limit;
  // Only the autopilot flies the turn and the burn: a deorbit program counting down alone
  // decides nothing, and a burn time passed without it must not hold the coast to single steps.
  if (!engaged_ || phase_ != Phase::AwaitBurn) return limit;
  // The turn is a condition on the state, not a time: close in on its predicted moment (from the
  // last navigation) in halving coasts, in single steps once the prediction says it is due, so
  // that the step that first meets it is stepped to, not coasted past; the burn likewise.
  const double to_burn = deorbit_.burn_time_s() - now_s;
  const double to_turn = to_burn - edl::kRetrogradeTurnDistanceM / std::max(nav_.v_N.norm(), 1.0);
  return std::min({limit, to_burn / 2.0, to_turn / 2.0});
}

bool EdlAutopilot::entry_attitude_settled() const {
  // On the navigation state, as the attitude loop would judge it.
  NavInput in;
  in.q_NB = nav_.q_NB;
  in.w_B = nav_.w_B;
  in.r_N = nav_.r_N;
  in.v_N = nav_.v_N;
  in.v_surface_N = mars::velocity_over_ground_N(nav_.r_N, nav_.v_N);
  return nav_settled(NavMode::Prograde, in);
}

void EdlAutopilot::on_contact() {
  descent_->notify_touchdown();
  phase_ = Phase::Landed;
}

void EdlAutopilot::on_touchdown() {
  phase_ = Phase::Landed;
  descent_->notify_touchdown();
  lander_.set_group_level(ThrusterGroup::Hover, 0.0);
  lander_.set_attitude_command(std::nullopt);
}

void EdlAutopilot::update(StepContext& ctx) {
  nav_ = navigate(ctx);
  if (deorbit_.active()) deorbit_.update(nav_, ctx.world.frames());
  if (engaged_) sequence(ctx);
  // Powered descent runs once the lander is free, under the autopilot or the pilot's programmes.
  if (lander_.aeroshell() == AeroshellState::Released && !lander_.landed() &&
      phase_ != Phase::Landed && (engaged_ || !descent_->autopilot()))
    fly_powered_descent(ctx);
}

void EdlAutopilot::fly_entry(StepContext& ctx) {
  if (!target_) target_ = lander_.ground_target(ctx.world);
  if (!target_) return;
  const EntryCommand cmd = entry_.update(nav_, ctx.world.frames(), *target_, ctx.dt_s);
  entry_command_ = cmd;
  lander_.set_bank_command(cmd.bank_rad);
  lander_.set_com_offset(Drm1Lander::com_for_trim_aoa(cmd.alpha_rad));
  // Programme 3: sideways RCS translation, as a fraction of what the jets give.
  const double jets = 2.0 * lander_.rcs().jet_thrust_n / std::max(nav_.mass_kg, 1.0);
  lander_.set_lateral_rcs(std::clamp(cmd.lateral_accel_mps2 / std::max(jets, 1e-9), -1.0, 1.0));
}

Vec3 EdlAutopilot::relative_to(const GroundTarget& t) const {
  // In the target's local horizon (north, east, up); "up" is the height of the feet above the
  // target's ground, from the navigated altitude and the target's known elevation.
  const double R = mars::kReferenceRadiusM;
  return {(nav_.geo.lat_rad - t.lat_rad) * R,
          wrap_pi(nav_.geo.lon_rad - t.lon_rad) * std::cos(t.lat_rad) * R,
          nav_.geo.alt_m - t.elevation_m - lander_.contact_height_m()};
}

bool EdlAutopilot::release_now(double agl) const {
  // Under the canopies the lander drifts along the track; what is left of the release error
  // after the parachute decision (the canopies' own drag, the wind) is taken out by letting it
  // go when the drift brings it abreast of the target, within a band about the manual's 4 km.
  if (agl > kReleaseBandTopAglM) return false;
  if (agl <= kReleaseBandFloorAglM) return true;
  const Vec3 v_h(nav_.v_surface_H.x(), nav_.v_surface_H.y(), 0.0);
  if (!target_ || v_h.norm() < kReleaseMinDriftMps) return agl < edl::kLanderReleaseAglM;
  const Vec3 r = relative_to(*target_);
  return Vec3(r.x(), r.y(), 0.0).dot(v_h.normalized()) >= 0.0;
}

void EdlAutopilot::fly_powered_descent(StepContext& ctx) {
  if (!target_) target_ = lander_.ground_target(ctx.world);
  const double R = mars::kReferenceRadiusM;
  if (!descent_target_) {
    // Fixed once, at release: the target, or the point short of it the engines can reach.
    GroundTarget t = target_.value_or(
        GroundTarget{nav_.geo.lon_rad, nav_.geo.lat_rad, nav_.geo.alt_m - nav_.agl_m});
    const double dn = (t.lat_rad - nav_.geo.lat_rad) * R;
    const double de = wrap_pi(t.lon_rad - nav_.geo.lon_rad) * std::cos(nav_.geo.lat_rad) * R;
    const double off = std::hypot(dn, de);
    if (off > kMaxDivertM) {
      const double k = kMaxDivertM / off;
      t.lat_rad = nav_.geo.lat_rad + k * dn / R;
      t.lon_rad = nav_.geo.lon_rad + k * de / (R * std::cos(nav_.geo.lat_rad));
      t.elevation_m = mars::terrain_elevation_m(t.lon_rad, t.lat_rad);
    }
    descent_target_ = t;
  }
  PoweredDescentInput in;
  in.r_H = relative_to(*descent_target_);
  in.v_H = nav_.v_surface_H;
  in.mass_kg = nav_.mass_kg;
  in.max_thrust_n = edl::kHoverEngineCount * edl::kHoverEngineThrustN;
  in.isp_s = edl::kHoverIspS;
  in.g_mps2 = mars::kGM / nav_.r_N.squaredNorm();
  const Mat3 H_N =
      ctx.world.frames().R_NP(nav_.mjd) * mars::R_PH(nav_.geo.lon_rad, nav_.geo.lat_rad);
  in.accel_meas_H = H_N.transpose() * lander_.telemetry().accel_nongrav_N;
  const Vec3 nose_H = H_N.transpose() * (nav_.q_NB * Vec3::UnitX());
  in.heading_rad = std::atan2(nose_H.y(), nose_H.x());
  in.thrust_axis_H = -(H_N.transpose() * (nav_.q_NB * Vec3::UnitZ()));
  in.t_s = nav_.t_s;
  const PoweredDescentCommand cmd = descent_->update(in, ctx.dt_s);

  if (cmd.engines_on && !engines_lit_) {
    engines_lit_ = true;
    event(ctx, "engines_ignite");
    phase_ = Phase::PoweredDescent;
  }
  if (!lander_.engine_doors_open()) lander_.set_engine_doors(true);
  lander_.set_group_level(ThrusterGroup::Hover, cmd.engines_on ? cmd.throttle : 0.0);
  // Engines (body -z) along the commanded thrust, nose on the commanded heading.
  const Vec3 z_N = -(H_N * cmd.thrust_dir_H).normalized();
  Vec3 x_N = H_N * Vec3(std::cos(cmd.heading_rad), std::sin(cmd.heading_rad), 0.0);
  x_N = (x_N - x_N.dot(z_N) * z_N).normalized();
  Mat3 m;
  m.col(0) = x_N;
  m.col(1) = z_N.cross(x_N);
  m.col(2) = z_N;
  lander_.set_nav_mode(NavMode::None);
  lander_.set_attitude_command(Quat(m).normalized());
  last_command_ = cmd;
}

void EdlAutopilot::sequence(StepContext& ctx) {
  const double alt = nav_.geo.alt_m;
  const double agl = nav_.agl_m;
  switch (phase_) {
    case Phase::Off:
    case Phase::Landed:
      return;
    case Phase::AwaitBurn: {
      if (!deorbit_.active() || !deorbit_.status().solved) return;
      const double to_go = deorbit_.burn_time_s() - nav_.t_s;
      if (!lander_.engine_doors_open()) lander_.set_engine_doors(true);  // the manual's n
      if (to_go * nav_.v_N.norm() < edl::kRetrogradeTurnDistanceM)
        lander_.set_nav_mode(NavMode::Retrograde);
      if (deorbit_.burn_now(nav_.t_s)) {
        // The burn is cut on the velocity the accelerometer has counted, not on the clock: at
        // ~80 km of downrange per m/s, a 1.6 % strong engine run for the planned time lands
        // 10 km short. The planned duration, with a margin, remains the backstop.
        burn_dv_goal_mps_ = deorbit_.status().burn_dv_mps;
        burn_dv_sensed_mps_ = 0.0;
        burn_level_ = 1.0;
        burn_end_time_s_ = nav_.t_s + kBurnBackstopFactor * deorbit_.status().burn_duration_s;
        lander_.set_group_level(ThrusterGroup::Main, burn_level_);
        event(ctx, "deorbit_burn_start");
        deorbit_.deactivate();
        enter(Phase::DeorbitBurn);
      }
      return;
    }
    case Phase::DeorbitBurn: {
      // What the last step's thrust level gave; at full level, a step gives `full_step`.
      const double sensed = nav_.accel_nongrav_B.norm() * ctx.dt_s;
      burn_dv_sensed_mps_ += sensed;
      const double full_step = burn_level_ > 0.0 ? sensed / burn_level_ : 0.0;
      const double to_go = burn_dv_goal_mps_ - burn_dv_sensed_mps_;
      const bool done = to_go <= 1e-6 || burn_level_ < 1.0 || nav_.t_s >= burn_end_time_s_ - 1e-9 ||
                        std::as_const(lander_).tanks()[Drm1Lander::kAeroshellTank].mass_kg <= 0.0;
      if (!done) {
        // The last step runs at the fraction of full thrust that ends on the goal.
        if (full_step > to_go) burn_level_ = std::clamp(to_go / full_step, 0.0, 1.0);
        lander_.set_group_level(ThrusterGroup::Main, burn_level_);
        return;
      }
      lander_.set_group_level(ThrusterGroup::Main, 0.0);
      // Turn to the entry attitude, heat shield forward, while the orbit frame is followed; the
      // coast then lets go of the jets (below).
      lander_.set_nav_mode(NavMode::Prograde);
      event(ctx, "deorbit_burn_end");
      enter(Phase::Coast);
      return;
    }
    case Phase::Coast:
      if (alt < edl::kEntryInterfaceAltM) {
        lander_.set_nav_mode(NavMode::Prograde);
        event(ctx, "entry_interface");
        enter(Phase::EntryPrograde);
      } else if (lander_.nav_mode() == NavMode::Prograde && entry_attitude_settled()) {
        // Prograde and turning with the orbit frame: the jets are let go, the command with them
        // (the hold's last one would otherwise fire on through the coast and spin the lander
        // up), and the lander coasts to the entry interface turning at the orbit's rate.
        lander_.set_nav_mode(NavMode::None);
        lander_.controls().rcs_rotation.setZero();
      }
      return;
    case Phase::EntryPrograde:
      if (alt < edl::kHoldLevelAltM) {
        lander_.set_nav_mode(NavMode::HoldLevel);
        event(ctx, "hold_level");
        enter(Phase::HoldLevel);
      }
      return;
    case Phase::HoldLevel:
      if (alt < edl::kTrimReleaseAltM ||
          std::as_const(lander_).tanks()[Drm1Lander::kAeroshellTank].mass_kg <= 0.0) {
        lander_.set_nav_mode(NavMode::None);
        lander_.set_com_offset(Drm1Lander::com_for_trim_aoa(edl::kNominalEntryAoaRad));
        lander_.set_bank_command(0.0);
        entry_.reset();
        event(ctx, "trim_release");
        enter(Phase::GuidedEntry);
      }
      return;
    case Phase::GuidedEntry:
      fly_entry(ctx);
      if (agl < chute_agl_m() + edl::kBackflipAboveChuteM) {
        lander_.start_backflip(ctx);
        enter(Phase::Backflip);
      }
      return;
    case Phase::Backflip: {
      fly_entry(ctx);
      // Entry guidance's deploy trigger decides, unless the pilot moved the chute height.
      const bool deploy = entry_command_ && chute_offset_m_ == 0.0 ? entry_command_->deploy_chutes
                                                                   : agl < chute_agl_m();
      if (deploy) {
        lander_.deploy_chutes(ctx);
        enter(Phase::Parachutes);
      }
      return;
    }
    case Phase::Parachutes:
      lander_.set_lateral_rcs(0.0);
      if (agl < edl::kBackplateJettisonAglM && lander_.backplate_attached())
        lander_.jettison_backplate(ctx);
      if (!lander_.backplate_attached() && release_now(agl)) {
        lander_.release_lander(ctx);
        enter(Phase::Released);
      }
      return;
    case Phase::Released:
    case Phase::PoweredDescent:
      if (agl < edl::kLegsDeployAglM && !lander_.legs_deployed()) lander_.deploy_legs(ctx);
      return;
  }
}

}  // namespace drm1
