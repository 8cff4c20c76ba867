// Effectors: a force a class adds is summed with gravity, engines and air, and only that.
#include <gtest/gtest.h>

#include "world/mars/constants.hpp"
#include "world/physics/effector.hpp"
#include "world/world.hpp"

using namespace drm1;

namespace {

/// A steady push along body x, as a tether or a cold-gas jet would give.
class SteadyPush final : public Effector {
 public:
  explicit SteadyPush(double newtons) : newtons_(newtons) {}
  std::string_view name() const override { return "steady push"; }
  void accumulate(const EffectorContext&, const RigidState&, Wrench& w) const override {
    w.force_B += Vec3(newtons_, 0, 0);
  }

 private:
  double newtons_;
};

class Ball final : public Vessel {
 public:
  Ball(std::string name, double push_n) : Vessel(std::move(name)), push_n_(push_n) {}
  std::string_view class_name() const override { return "ball"; }
  void set_class_caps() override {
    parts().push_back({"ball", 1000.0, Vec3::Zero(), Vec3(0.5, 0.5, 0.5)});
    if (push_n_ != 0.0) effectors().push_back(std::make_unique<SteadyPush>(push_n_));
  }

 private:
  double push_n_;
};

}  // namespace

TEST(Effectors, AClassEffectorAddsExactlyItsImpulse) {
  World w(54613.125);
  for (auto [name, push] : {std::pair{"free", 0.0}, std::pair{"pushed", 20.0}}) {
    auto b = std::make_unique<Ball>(name, push);
    b->set_class_caps();
    RigidState s;
    const double r = mars::kReferenceRadiusM + 500e3;
    s.r_N = Vec3(r, 0, 0);
    s.v_N = Vec3(0, std::sqrt(mars::kGM / r), 0);
    b->set_state(s);
    Vessel& added = w.add_vessel(std::move(b));
    ASSERT_EQ(added.effectors().size(), push != 0.0 ? 4u : 3u);
    EXPECT_EQ(added.effectors().front()->name(), "gravity");
  }
  for (int i = 0; i < 500; ++i) w.step();  // 10 s: 20 N on 1 t gives 0.2 m/s along x
  const Vec3 dv = w.find_vessel("pushed")->state().v_N - w.find_vessel("free")->state().v_N;
  EXPECT_NEAR(dv.x(), 0.2, 1e-4);
  EXPECT_NEAR(dv.y(), 0.0, 1e-4);
  EXPECT_NEAR(dv.z(), 0.0, 1e-9);
}
