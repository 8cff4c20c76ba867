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

}  // namespace drm1
