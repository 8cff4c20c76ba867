// A plain box for the surface-site tests and benchmarks: no legs, nothing but its hull.
#pragma once

#include <optional>
#include <string>
#include <string_view>

#include "world/mars/constants.hpp"
#include "world/world.hpp"

namespace drm1::fixtures {

class BoxVessel final : public Vessel {
 public:
  explicit BoxVessel(std::string name, double mass_kg = 500.0, Vec3 half_m = Vec3(0.6, 0.6, 0.5))
      : Vessel(std::move(name)), mass_(mass_kg), half_(half_m) {
    set_class_caps();
  }
  std::string_view class_name() const override { return "test_box"; }
  void set_class_caps() override {
    // A solid box: I = m (b^2 + c^2) / 3 about each axis, with half sides a, b, c.
    const Vec3 k2 = Vec3(half_.y() * half_.y() + half_.z() * half_.z(),
                         half_.x() * half_.x() + half_.z() * half_.z(),
                         half_.x() * half_.x() + half_.y() * half_.y()) /
                    3.0;
    parts().push_back({"box", mass_, Vec3::Zero(), k2.cwiseSqrt()});
  }
  std::optional<ContactBodyShape> contact_shape() const override {
    ContactBodyShape s;
    const MassProperties mp = mass_properties();
    s.mass_kg = mp.mass_kg;
    s.inertia_B = mp.inertia_B;
    s.hull_half_extents_B = half_;
    return s;
  }
  double contact_height_m() const override { return half_.z(); }
  const Vec3& half_m() const { return half_; }

 private:
  double mass_;
  Vec3 half_;
};

/// Body axes level over (lon, lat) at time mjd, nose north: z down, riding the planet.
inline RigidState resting_over(const World& w, double lon, double lat, double alt_m) {
  const auto& frames = w.frames();
  const Vec3 r_P = mars::fixed_from_geo({lon, lat, alt_m});
  const Mat3 H = mars::R_PH(lon, lat);  // north, east, up
  Mat3 m;
  m.col(0) = H.col(0);
  m.col(1) = H.col(1);
  m.col(2) = -H.col(2);
  RigidState s;
  s.r_N = frames.position_P_to_N(r_P, w.mjd());
  s.v_N = frames.velocity_P_to_N(r_P, Vec3::Zero(), w.mjd());
  s.q_NB = Quat(frames.R_NP(w.mjd()) * m).normalized();
  s.w_B = s.q_NB.conjugate() * mars::MarsFrames::spin_N();
  return s;
}

/// Adds a box at rest relative to the ground, level, its CoM at alt_m over (lon, lat).
inline BoxVessel& drop_box(World& w, const std::string& name, double lon, double lat,
                           double alt_m) {
  auto b = std::make_unique<BoxVessel>(name);
  b->set_state(resting_over(w, lon, lat, alt_m));
  return static_cast<BoxVessel&>(w.add_vessel(std::move(b)));
}

}  // namespace drm1::fixtures
