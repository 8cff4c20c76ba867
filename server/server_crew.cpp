// The crew messages (`crew`, `crew_add`, `eva`, `board`, `transfer`): checked here, applied by the
// world at the next tick, answered with `ok` or a `refused` error naming UMMu's reason.
#include "protocol/wire.hpp"
#include "server/command_json.hpp"
#include "server/command_reply.hpp"
#include "server/server.hpp"
#include "world/world.hpp"

namespace drm1::server {

using protocol::ErrorCode;
using protocol::ProtocolError;
using json = nlohmann::json;

void Server::on_crew(Session& s, const json& m, const json& id) {
  const std::string vessel = protocol::require_string(m, "vessel", 128);
  const auto snap = snapshot_of(s);
  const auto& report = vessel_in(*snap, vessel);
  if (!report.crew)
    throw ProtocolError(ErrorCode::BadValue,
                        "'" + vessel + "' is a " + report.class_name + ", which carries no crew");
  json r = protocol::ok_reply(id);
  r["vessel"] = vessel;
  r["tick"] = snap->tick;
  r["t"] = snap->t_s;
  r.update(json(*report.crew));
  s.send(r);
}

void Server::on_crew_add(Session& s, const json& m, const json& id) {
  CrewAddCommand command = crew_add_command_from_json(m);
  vessel_in(*snapshot_of(s), command.vessel);
  require_commander(s, command.vessel);
  std::string vessel = command.vessel;
  mission_of(s).submit(
      {std::move(command), s.name, vessel_reply(replier(s), id, std::move(vessel), nullptr)});
}

void Server::on_eva(Session& s, const json& m, const json& id) {
  EvaCommand command = eva_command_from_json(m);
  vessel_in(*snapshot_of(s), command.vessel);
  require_commander(s, command.vessel);
  std::string vessel = command.vessel;
  mission_of(s).submit(
      {std::move(command), s.name, vessel_reply(replier(s), id, std::move(vessel), nullptr)});
}

void Server::on_board(Session& s, const json& m, const json& id) {
  BoardCommand command = board_command_from_json(m);
  const auto snap = snapshot_of(s);
  vessel_in(*snap, command.vessel);
  vessel_in(*snap, command.into);
  require_commander(s, command.vessel);
  // The claim outlives the walker: the same pilot walks the member on their next EVA.
  std::string vessel = command.vessel;
  mission_of(s).submit(
      {std::move(command), s.name, vessel_reply(replier(s), id, std::move(vessel), nullptr)});
}

void Server::on_transfer(Session& s, const json& m, const json& id) {
  TransferCommand command = transfer_command_from_json(m);
  const auto snap = snapshot_of(s);
  vessel_in(*snap, command.from);
  vessel_in(*snap, command.to);
  require_commander(s, command.from);
  std::string vessel = command.from;
  mission_of(s).submit(
      {std::move(command), s.name, vessel_reply(replier(s), id, std::move(vessel), nullptr)});
}

}  // namespace drm1::server
