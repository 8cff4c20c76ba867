// What the flight computers hold, as state records: the deorbit program, entry guidance,
// powered descent and the autopilot that sequences them. Every member that changes in flight is
// listed here; the tuning in their configs is the build's, except what keys change (the entry
// programmes, the deorbit glide's angle of attack and bank).
#include "world/gnc/flight_software_state.hpp"

#include "world/gnc/deorbit_program.hpp"
#include "world/gnc/edl_autopilot.hpp"
#include "world/gnc/entry_guidance.hpp"
#include "world/gnc/powered_descent.hpp"
#include "world/scenario/scenario_text.hpp"

namespace drm1 {

void exchange(scenario::StateIo& io, mars::Geo& g) {
  io.values(g.lon_rad, g.lat_rad, g.alt_m);
}

void exchange(scenario::StateIo& io, GroundTarget& t) {
  io.values(t.lon_rad, t.lat_rad, t.elevation_m);
}

void exchange(scenario::StateIo& io, NavState& n) {
  io.values(n.t_s, n.mjd, n.r_N, n.v_N, n.q_NB, n.w_B);
  exchange(io, n.geo);
  io.values(n.agl_m, n.v_surface_H, n.accel_nongrav_B, n.mass_kg);
}

void exchange(scenario::StateIo& io, EntryPrediction& p) {
  io.values(p.reached_chute, p.time_to_chute_s);
  exchange(io, p.chute_geo);
  io.values(p.chute_speed_mps, p.max_g, p.time_to_max_g_s, p.glide_m);
  exchange(io, p.release_geo);
  io.values(p.time_to_release_s, p.downrange_m, p.crossrange_m, p.miss_m, p.time_to_flip_s,
            p.steps);
}

// The records below are this file's alone; outside the unnamed namespace so that the optional
// record of the header finds them.
void exchange(scenario::StateIo& io, DeorbitStatus& s);
void exchange(scenario::StateIo& io, EntryCommand& c);
void exchange(scenario::StateIo& io, PoweredDescentCommand& c);

void exchange(scenario::StateIo& io, DeorbitStatus& s) {
  io.values(s.active, s.burn_at_km, s.so_far_km, s.to_go_km, s.aoa_deg, s.lift_to_drag, s.glide_km,
            s.entry_velocity_mps, s.entry_angle_deg, s.periapsis_speed_mps, s.eccentricity,
            s.entry_true_anomaly_deg, s.free_km, s.manual_burn_at_km, s.manual_to_go_km, s.solved,
            s.reachable, s.burn_time_s, s.distance_to_go_m, s.burn_duration_s, s.burn_dv_mps,
            s.release_time_s);
  exchange(io, s.prediction);
  io.value(s.orbits_ahead);
}

void exchange(scenario::StateIo& io, EntryCommand& c) {
  io.values(c.bank_rad, c.alpha_rad, c.deploy_chutes, c.chute_agl_m, c.lateral_accel_mps2,
            c.lateral_accel_N);
  exchange(io, c.prediction);
  io.values(c.density_scale, c.lift_scale, c.range_triggered, c.frozen, c.terminal,
            c.trigger_downrange_m);
}

void exchange(scenario::StateIo& io, PoweredDescentCommand& c) {
  io.values(c.engines_on, c.throttle, c.thrust_dir_H, c.heading_rad, c.stage, c.p1, c.p2, c.p3,
            c.p4, c.ignition_alt_m, c.light_at_m, c.set_descent_rate_mps, c.touchdown_imminent);
}

namespace {

constexpr std::string_view kAutopilotKey = "AUTOPILOT";
constexpr std::string_view kDeorbitKey = "DEORBIT_PROGRAM";
constexpr std::string_view kEntryKey = "ENTRY_GUIDANCE";
constexpr std::string_view kDescentKey = "POWERED_DESCENT";

}  // namespace

void DeorbitProgram::exchange_state(scenario::StateIo& io) {
  io.values(cfg_.aoa_rad, cfg_.planning_bank_rad, engine_.thrust_n, engine_.isp_s);
  exchange(io, target_);
  exchange(io, status_);
  io.values(last_r_N_, swept_rad_, next_replan_s_, replan_manual_);
}

void EntryGuidance::exchange_state(scenario::StateIo& io) {
  io.values(cfg_.predictor_corrector, cfg_.programme_com, cfg_.programme_bank, cfg_.programme_rcs);
  exchange(io, cmd_);
  io.values(started_, next_cycle_s_, lever_, bank_sign_, density_scale_, ld_scale_, filter_started_,
            model_drag_, sign_chosen_, triggered_, trigger_prev_t_, trigger_prev_dr_, flip_start_s_,
            chute_start_s_, deploy_fired_, deploy_prev_t_, deploy_prev_dr_, flip_bank_,
            terminal_started_, terminal_bank_, terminal_energy_, terminal_signed_, com_alpha_,
            programme_bank_);
}

void PoweredDescentGuidance::exchange_state(scenario::StateIo& io) {
  io.values(autopilot_, pilot_p1_, pilot_p2_, pilot_p3_, pilot_p4_, active_p1_, active_p2_,
            active_p3_, active_p4_, set_rate_mps_, stage_, ignited_, terminal_, landed_,
            ignition_t_s_, ignition_alt_m_, light_at_m_, pred_alt_m_, pred_tgo_s_, ignition_dir_H_,
            stage_t_s_, t_go_s_, tgo_low_s_, tgo_low_t_s_, plan_shape_, thrust_scale_,
            last_throttle_, lit_time_s_, hold_heading_rad_, heading_held_);
}

void EdlAutopilot::exchange_own_state(scenario::StateIo& io) {
  io.values(engaged_, phase_);
  exchange(io, nav_);
  exchange(io, target_);
  exchange(io, descent_target_);
  io.values(chute_offset_m_, engines_lit_);
  exchange(io, entry_command_);
  io.values(burn_end_time_s_, burn_dv_goal_mps_, burn_dv_sensed_mps_, burn_level_);
  for (bool& p : last_programmes_) io.value(p);
  exchange(io, last_command_);
}

void EdlAutopilot::save_state(std::vector<std::pair<std::string, std::string>>& lines) const {
  // The writer only reads the fields it is handed; the one list serves both ways.
  auto& self = const_cast<EdlAutopilot&>(*this);
  lines.emplace_back(kAutopilotKey, scenario::record_text([&](scenario::StateIo& io) {
                       self.exchange_own_state(io);
                     }));
  lines.emplace_back(kDeorbitKey, scenario::record_text([&](scenario::StateIo& io) {
                       self.deorbit_.exchange_state(io);
                     }));
  lines.emplace_back(kEntryKey, scenario::record_text([&](scenario::StateIo& io) {
                       self.entry_.exchange_state(io);
                     }));
  lines.emplace_back(kDescentKey, scenario::record_text([&](scenario::StateIo& io) {
                       self.descent_->exchange_state(io);
                     }));
}

bool EdlAutopilot::load_state_line(std::string_view key, std::string_view value,
                                   std::optional<std::string>& error) {
  if (scenario::key_equals(key, kAutopilotKey)) {
    error = scenario::read_record(kAutopilotKey, value,
                                  [&](scenario::StateIo& io) { exchange_own_state(io); });
    if (!error && (phase_ < Phase::Off || phase_ > Phase::Landed)) {
      error = std::string(kAutopilotKey) + ": no autopilot phase numbered " +
              std::to_string(static_cast<int>(phase_));
      phase_ = Phase::Off;
    }
    return true;
  }
  if (scenario::key_equals(key, kDeorbitKey)) {
    error = scenario::read_record(kDeorbitKey, value,
                                  [&](scenario::StateIo& io) { deorbit_.exchange_state(io); });
    return true;
  }
  if (scenario::key_equals(key, kEntryKey)) {
    error = scenario::read_record(kEntryKey, value,
                                  [&](scenario::StateIo& io) { entry_.exchange_state(io); });
    return true;
  }
  if (scenario::key_equals(key, kDescentKey)) {
    error = scenario::read_record(kDescentKey, value,
                                  [&](scenario::StateIo& io) { descent_->exchange_state(io); });
    return true;
  }
  return false;
}

}  // namespace drm1
