// The bookkeeping of surface sites: which vessel is where, which site covers a point.
#include "world/surface_site.hpp"

#include <algorithm>

#include "world/physics/surface_contact.hpp"

namespace drm1 {

SurfaceSite::SurfaceSite(std::string name, double lon_rad, double lat_rad)
    : name_(std::move(name)), contact_(std::make_unique<SurfaceContact>(lon_rad, lat_rad)) {}

SurfaceSite::~SurfaceSite() = default;

SurfaceSites::Place SurfaceSites::find(const Vessel& v) {
  const auto it = by_vessel_.find(&v);
  if (it == by_vessel_.end()) return {};
  const auto m = it->second->members().find(v.name());
  return {it->second, &m->second};
}

SurfaceSite* SurfaceSites::covering(const Vec3& r_P, bool occupied) {
  for (auto& s : sites_) {
    if (occupied && !std::any_of(s->members().begin(), s->members().end(),
                                 [](const auto& m) { return m.second.body >= 0; })) {
      continue;
    }
    if (s->contact().covers(s->contact().fixed_to_local(r_P))) return s.get();
  }
  return nullptr;
}

SurfaceSite& SurfaceSites::create(double lon_rad, double lat_rad) {
  sites_.push_back(
      std::make_unique<SurfaceSite>("site-" + std::to_string(++made_), lon_rad, lat_rad));
  return *sites_.back();
}

SurfaceSites::Place SurfaceSites::join(SurfaceSite& site, Vessel& v) {
  SiteMember& m = site.members()[v.name()];
  m = SiteMember{};
  m.vessel = &v;
  by_vessel_[&v] = &site;
  return {&site, &m};
}

SurfaceSites::Place SurfaceSites::move(const Vessel& v, SurfaceSite& to) {
  const Place from = find(v);
  SiteMember m = *from.member;
  from.site->members().erase(v.name());
  SiteMember& moved = to.members()[v.name()];
  moved = m;
  by_vessel_[&v] = &to;
  return {&to, &moved};
}

void SurfaceSites::drop_leavers() {
  for (auto& s : sites_) {
    auto& members = s->members();
    for (auto it = members.begin(); it != members.end();) {
      if (it->second.leaving) {
        by_vessel_.erase(it->second.vessel);
        it = members.erase(it);
      } else {
        ++it;
      }
    }
  }
  std::erase_if(sites_, [](const auto& s) { return s->members().empty(); });
}

}  // namespace drm1
