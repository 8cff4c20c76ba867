// Turns world state into the protocol's telemetry records (the run report and, later, `state`).
#pragma once

#include "protocol/telemetry.hpp"
#include "world/world.hpp"

namespace drm1::server {

protocol::VesselReport vessel_report(const World& world, const Vessel& v);
std::vector<protocol::VesselReport> vessel_reports(const World& world);

}  // namespace drm1::server
