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

void Server::submit_crew(Session& s, WorldCommand command,
                         std::initializer_list<std::string> named, const std::string& commander,
                         const json& id) {
  const auto snap = snapshot_of(s);
  for (const std::string& v : named) vessel_in(*snap, v);
  require_commander(s, commander);
  mission_of(s).submit(
      {std::move(command), s.name, vessel_reply(replier(s), id, commander, nullptr)});
}

void Server::on_crew_add(Session& s, const json& m, const json& id) {
  CrewAddCommand c = crew_add_command_from_json(m);
  const std::string vessel = c.vessel;
  submit_crew(s, std::move(c), {vessel}, vessel, id);
}

void Server::on_eva(Session& s, const json& m, const json& id) {
  EvaCommand c = eva_command_from_json(m);
  const std::string vessel = c.vessel;
  submit_crew(s, std::move(c), {vessel}, vessel, id);
}

void Server::on_board(Session& s, const json& m, const json& id) {
  // The claim outlives the walker: the same pilot walks the member on their next EVA.
  BoardCommand c = board_command_from_json(m);
  const std::string walker = c.vessel, into = c.into;
  submit_crew(s, std::move(c), {walker, into}, walker, id);
}

void Server::on_transfer(Session& s, const json& m, const json& id) {
  TransferCommand c = transfer_command_from_json(m);
  const std::string from = c.from, to = c.to;
  submit_crew(s, std::move(c), {from, to}, from, id);
}

}  // namespace drm1::server
