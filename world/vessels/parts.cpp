// Sums mass parts and tanks into mass, centre of mass and inertia (parallel-axis theorem).
#include "world/vessels/parts.hpp"

namespace drm1 {
namespace {

void add_point_inertia(Mat3& inertia, double m, const Vec3& d) {
  inertia += m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
}

}  // namespace

MassProperties mass_properties(const std::vector<MassPart>& parts,
                               const std::vector<PropellantTank>& tanks) {
  MassProperties mp;
  Vec3 moment = Vec3::Zero();
  for (const auto& p : parts) {
    if (!p.present) continue;
    mp.mass_kg += p.mass_kg;
    moment += p.mass_kg * p.position_B;
  }
  for (const auto& t : tanks) {
    if (!t.present) continue;
    mp.mass_kg += t.mass_kg;
    moment += t.mass_kg * t.position_B;
  }
  if (mp.mass_kg <= 0.0) {
    mp.mass_kg = 1.0;  // a vessel with nothing left still needs a finite body to integrate
    return mp;
  }
  mp.com_B = moment / mp.mass_kg;
  Mat3 inertia = Mat3::Zero();
  for (const auto& p : parts) {
    if (!p.present) continue;
    const Vec3 k2 = p.gyration_radii_m.cwiseProduct(p.gyration_radii_m);
    inertia += p.mass_kg * k2.asDiagonal().toDenseMatrix();
    add_point_inertia(inertia, p.mass_kg, p.position_B - mp.com_B);
  }
  for (const auto& t : tanks) {
    if (!t.present) continue;
    add_point_inertia(inertia, t.mass_kg, t.position_B - mp.com_B);
  }
  // Keep the tensor invertible for point-like vessels (a lone parachute, a crew member).
  const double floor = 1e-3 * mp.mass_kg;
  for (int i = 0; i < 3; ++i) inertia(i, i) = std::max(inertia(i, i), floor);
  mp.inertia_B = inertia;
  return mp;
}

MassProperties combine_mass_properties(const std::vector<PlacedMass>& bodies) {
  MassProperties sum;
  sum.mass_kg = 0.0;
  Vec3 moment = Vec3::Zero();
  for (const auto& b : bodies) {
    sum.mass_kg += b.mp.mass_kg;
    moment += b.mp.mass_kg * (b.pose.p_P + b.pose.R_PC * b.mp.com_B);
  }
  sum.com_B = moment / sum.mass_kg;
  Mat3 inertia = Mat3::Zero();
  for (const auto& b : bodies) {
    inertia += b.pose.R_PC * b.mp.inertia_B * b.pose.R_PC.transpose();
    add_point_inertia(inertia, b.mp.mass_kg, b.pose.p_P + b.pose.R_PC * b.mp.com_B - sum.com_B);
  }
  sum.inertia_B = inertia;
  return sum;
}

}  // namespace drm1
