// Masses from the manual's section 4; drag areas from each part's size.
#include "world/vessels/jettisoned_part.hpp"

#include <algorithm>

#include "world/mars/constants.hpp"
#include "world/scenario/scenario_text.hpp"
#include "world/scenario/state_record.hpp"
#include "world/vessels/drm1_edl_figures.hpp"
#include "world/vessels/drm1_mass_budget.hpp"

namespace drm1 {

RenderPart parachutes_render_part(double deployed_s, double now_s) {
  RenderPart chutes = RenderPart::named("DRM1_parachutes");
  chutes.states = {
      {"deployed_s", deployed_s},
      {"inflation", std::clamp((now_s - deployed_s) / edl::kChuteInflationS, 0.0, 1.0)}};
  return chutes;
}

JettisonedPart::JettisonedPart(std::string name, Kind kind)
    : Vessel(std::move(name)), kind_(kind) {}

std::string_view JettisonedPart::class_name() const {
  switch (kind_) {
    case Kind::Connector:
      return "DRM1_connector";
    case Kind::Backplate:
      return "DRM1_backplate";
    case Kind::Aeroshell:
      return "DRM1_aeroshell";
    case Kind::Parachute:
      return "DRM1_parachute";
  }
  return "DRM1_aeroshell";
}

namespace {
constexpr std::string_view kPartStateKey = "PART_STATE";
}

bool JettisonedPart::load_state_line(std::string_view key, std::string_view value,
                                     std::optional<StateLineError>& error) {
  if (!scenario::key_equals(key, kPartStateKey)) return false;
  if (auto e = scenario::read_record(kPartStateKey, value, [&](scenario::StateIo& io) {
        io.values(chutes_deployed_s_, now_s_, owner_);
      }))
    error = StateLineError{*e};
  return true;
}

void JettisonedPart::save_state(std::vector<std::pair<std::string, std::string>>& lines) const {
  double deployed = chutes_deployed_s_, now = now_s_;
  std::string owner = owner_;
  lines.emplace_back(kPartStateKey, scenario::record_text([&](scenario::StateIo& io) {
                       io.values(deployed, now, owner);
                     }));
}

void JettisonedPart::set_class_caps() {
  double mass = 0, k = 1;
  switch (kind_) {
    case Kind::Connector:
      mass = budget::kConnectorKg;
      drag_area_m2_ = 1.0 * 20.0;
      k = 2.0;
      break;
    case Kind::Backplate:
      mass = budget::kBackplateKg;
      drag_area_m2_ = 1.2 * 78.5;  // a 10 m disc
      k = 3.0;
      break;
    case Kind::Aeroshell:
      mass = budget::kAeroshellKg;
      drag_area_m2_ = 0.8 * 110.0;  // the manual's 110 m^2 side-on area
      k = 4.0;
      break;
    case Kind::Parachute:
      // One of four 50 m canopies (CD 0.45), partly collapsed once cut loose.
      mass = budget::kParachutesKg / 4.0;
      drag_area_m2_ = 0.45 * 1963.5 * 0.3;
      k = 5.0;
      break;
  }
  parts().push_back({std::string(class_name()), mass, Vec3::Zero(), Vec3(k, k, k)});
}

AeroForces JettisonedPart::aerodynamics(const AeroInput& in) const {
  AeroForces f;
  const double speed = in.airspeed_B.norm();
  double area = drag_area_m2_;
  if (chutes_deployed_s_ >= 0.0) area += edl::chute_drag_area_m2(now_s_ - chutes_deployed_s_);
  if (speed > 1e-9) f.force_B = -in.dynamic_pressure_pa * area * in.airspeed_B / speed;
  return f;
}

std::vector<RenderPart> JettisonedPart::render_parts(const WorldServices& world) const {
  std::vector<RenderPart> parts = Vessel::render_parts(world);
  if (chutes_deployed_s_ >= 0.0 && !landed() && !crashed())
    parts.push_back(parachutes_render_part(chutes_deployed_s_, world.mission_time_s()));
  return parts;
}

void JettisonedPart::pre_step(StepContext& ctx) {
  now_s_ = ctx.world.mission_time_s();
}

void JettisonedPart::on_touchdown(bool, const Telemetry&, StepContext& ctx) {
  if (chutes_deployed_s_ < 0.0) return;
  chutes_deployed_s_ = -1.0;
  // The canopies settle around the shell, one to each side.
  for (int i = 0; i < edl::kChuteCount; ++i) {
    auto chute = std::make_unique<JettisonedPart>(owner_ + "_chute" + std::to_string(i + 1),
                                                  Kind::Parachute);
    chute->set_class_caps();
    const double a = i * kPi / 2;
    const double d = 40.0 / mars::kReferenceRadiusM;
    chute->set_landed({surface_fix()->lon_rad + d * std::cos(a) / std::cos(surface_fix()->lat_rad),
                       surface_fix()->lat_rad + d * std::sin(a), a});
    chute->set_state(state());
    ctx.world.spawn(std::move(chute));
  }
}

double JettisonedPart::contact_height_m() const {
  return kind_ == Kind::Aeroshell ? 3.0 : 0.5;
}

}  // namespace drm1
