// Surface sites: one Bullet world per place where things come down, shared by all that is there.
#pragma once

#include <map>
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "world/math.hpp"
#include "world/vessels/vessel.hpp"

namespace drm1 {

class SurfaceContact;

/// A vessel's place at a site. A vessel joins when it comes down within a few hundred metres
/// and gets a body once it is low enough to touch (World::site_member_for has the heights).
struct SiteMember {
  Vessel* vessel = nullptr;
  int body = -1;                // its body in the site's SurfaceContact; -1 while it flies above it
  bool touched = false;         // the first contact has been seen (the contact light)
  double touched_t_s = 0.0;     // mission time of that first contact
  bool leaving = false;         // dropped at the end of the chunk
  Telemetry impact;             // telemetry at the first contact
  Vec3 accel_N = Vec3::Zero();  // non-gravitational acceleration over the last step
  bool moved = false;           // Bullet moved it in this chunk (it was awake)
  bool kinematic = false;       // a walker: it stands here and moves itself, without a body
  /// The force (L axes) last applied for gravity: what a sleeping body gets, so that one woken
  /// in mid-step by a body landing on it still weighs what it did.
  Vec3 weight_L = Vec3::Zero();
};

/// One place on the ground: its contact world (the heightfield, anchored in a planet-fixed frame
/// L) and the vessels in it.
class SurfaceSite {
 public:
  SurfaceSite(std::string name, double lon_rad, double lat_rad);
  ~SurfaceSite();
  SurfaceSite(const SurfaceSite&) = delete;
  SurfaceSite& operator=(const SurfaceSite&) = delete;

  const std::string& name() const { return name_; }
  SurfaceContact& contact() { return *contact_; }
  const SurfaceContact& contact() const { return *contact_; }
  /// By vessel name: a fixed order for the step, whatever the addresses.
  std::map<std::string, SiteMember, std::less<>>& members() { return members_; }
  /// Mission time since which every awake body here has been landed, unpushed and slow
  /// (World::sleep_if_settled puts the site to sleep after a while of it).
  double settling_since_s = 0.0;

 private:
  std::string name_;
  std::unique_ptr<SurfaceContact> contact_;
  std::map<std::string, SiteMember, std::less<>> members_;
};

/// The world's sites, in the order they were made.
class SurfaceSites {
 public:
  struct Place {
    SurfaceSite* site = nullptr;
    SiteMember* member = nullptr;
    explicit operator bool() const { return member != nullptr; }
  };

  Place find(const Vessel& v);
  Place find(const Vessel& v) const { return const_cast<SurfaceSites*>(this)->find(v); }
  /// The first site whose heightfield covers a planet-fixed point (SurfaceContact::covers);
  /// with `occupied`, only a site that holds bodies.
  SurfaceSite* covering(const Vec3& r_P, bool occupied);
  /// A new site anchored at (lon, lat); its heightfield takes tens of milliseconds to build.
  SurfaceSite& create(double lon_rad, double lat_rad);
  Place join(SurfaceSite& site, Vessel& v);
  /// Moves a member (without a body) to another site.
  Place move(const Vessel& v, SurfaceSite& to);
  /// Erases the members marked leaving (their bodies already removed), then empty sites.
  void drop_leavers();
  std::vector<std::unique_ptr<SurfaceSite>>& all() { return sites_; }

 private:
  std::vector<std::unique_ptr<SurfaceSite>> sites_;
  std::unordered_map<const Vessel*, SurfaceSite*> by_vessel_;  // lookups only, never iterated
  int made_ = 0;
};

}  // namespace drm1
