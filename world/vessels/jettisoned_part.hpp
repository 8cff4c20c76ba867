// Hardware a lander leaves behind (connector, backplate, aeroshell, parachutes): unpowered
// vessels of their own that fly on under drag and come to rest on the ground.
#pragma once

#include <string>

#include "world/vessels/vessel.hpp"

namespace drm1 {

/// The four canopies opened at `deployed_s` as the renderer draws them at `now_s` (on the lander,
/// then on the aeroshell that takes them along).
RenderPart parachutes_render_part(double deployed_s, double now_s);

class JettisonedPart final : public Vessel {
 public:
  enum class Kind { Connector, Backplate, Aeroshell, Parachute };

  JettisonedPart(std::string name, Kind kind);

  std::string_view class_name() const override;
  void set_class_caps() override;
  AeroForces aerodynamics(const AeroInput& in) const override;
  double contact_height_m() const override;
  /// Spent hardware only "crashes" if it hits far harder than its chutes or shell allow.
  double crash_speed_mps() const override { return 60.0; }
  Kind kind() const { return kind_; }
  /// The aeroshell leaves with the four parachutes still on it (opened at `deployed_s`);
  /// on the ground they separate as vessels of their own.
  void attach_chutes(double deployed_s, std::string owner) {
    chutes_deployed_s_ = deployed_s;
    owner_ = std::move(owner);
  }
  void pre_step(StepContext& ctx) override;
  /// PART_STATE: the canopies it carries (when they opened, for whom) and its clock.
  bool load_state_line(std::string_view key, std::string_view value,
                       std::optional<StateLineError>& error) override;
  void save_state(std::vector<std::pair<std::string, std::string>>& lines) const override;
  /// The part's mesh, and the lander's canopies while they still fly on the aeroshell.
  std::vector<RenderPart> render_parts(const WorldServices& world) const override;
  void on_touchdown(bool crashed, const Telemetry& impact, StepContext& ctx) override;

 private:
  Kind kind_;
  double drag_area_m2_ = 1.0;  // CD * A
  double chutes_deployed_s_ = -1.0;
  double now_s_ = 0.0;
  std::string owner_;  // the lander the chutes are named after
};

}  // namespace drm1
