// Sums mass parts and tanks into mass, centre of mass and inertia (parallel-axis theorem).
#include "world/vessels/parts.hpp"

#include <algorithm>

namespace drm1 {
namespace {

void add_point_inertia(Mat3& inertia, double m, const Vec3& d) {
  inertia += m * (d.squaredNorm() * Mat3::Identity() - d * d.transpose());
}

}  // namespace

void MassSum::add_point(double m, const Vec3& p) {
  mass_kg += m;
  moment += m * p;
  add_point_inertia(inertia_origin, m, p);
}

void MassSum::add_part(double m, const Vec3& p, const Vec3& gyration_radii_m) {
  add_point(m, p);
  inertia_origin +=
      m * gyration_radii_m.cwiseProduct(gyration_radii_m).asDiagonal().toDenseMatrix();
}

MassProperties MassSum::about_centre() const {
  MassProperties mp;
  if (mass_kg <= 0.0) {
    mp.mass_kg = 1.0;  // a vessel with nothing left still needs a finite body to integrate
    return mp;
  }
  mp.mass_kg = mass_kg;
  mp.com_B = moment / mass_kg;
  // Parallel axes, the other way: from the origin to the centre of mass.
  Mat3 inertia = inertia_origin;
  add_point_inertia(inertia, -mass_kg, mp.com_B);
  // Keep the tensor invertible for point-like vessels (a lone parachute, a crew member).
  const double floor = 1e-3 * mass_kg;
  for (int i = 0; i < 3; ++i) inertia(i, i) = std::max(inertia(i, i), floor);
  mp.inertia_B = inertia;
  return mp;
}

MassSum sum_parts(const std::vector<MassPart>& parts) {
  MassSum sum;
  for (const MassPart& p : parts)
    if (p.present) sum.add_part(p.mass_kg, p.position_B, p.gyration_radii_m);
  return sum;
}

MassSum sum_parts(const std::vector<MassPart>& parts, const std::vector<double>& part_mass_kg) {
  MassSum sum;
  for (std::size_t i = 0; i < parts.size(); ++i)
    if (parts[i].present)
      sum.add_part(part_mass_kg[i], parts[i].position_B, parts[i].gyration_radii_m);
  return sum;
}

void MassSum::add_tanks(const std::vector<PropellantTank>& tanks) {
  for (const PropellantTank& t : tanks)
    if (t.present) add_point(t.mass_kg, t.position_B);
}

void MassSum::add(const MassSum& other) {
  mass_kg += other.mass_kg;
  moment += other.moment;
  inertia_origin += other.inertia_origin;
}

void MassSum::add_body(const MassProperties& body, const RelativePose& pose) {
  const Vec3 centre = pose.p_P + pose.R_PC * body.com_B;
  add_point(body.mass_kg, centre);
  inertia_origin += pose.R_PC * body.inertia_B * pose.R_PC.transpose();
}

}  // namespace drm1
