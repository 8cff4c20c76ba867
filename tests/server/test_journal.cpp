// The command journal: its frames read back whole, torn or refused; and over real sockets, a
// served mission and its replay end in the same world, an `ok` under --journal-sync always
// survives SIGKILL, a torn last record is dropped with a warning and a corrupt one refused.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "server/journal.hpp"
#include "server/mission_journal.hpp"
#include "server/runner.hpp"
#include "server_fixture.hpp"
#include "server_process.hpp"
#include "world/scenario/scenario_text.hpp"

namespace drm1::test {
namespace {

using json = nlohmann::json;
using namespace std::chrono_literals;
namespace fs = std::filesystem;

// ---- frames --------------------------------------------------------------------------------

std::string three_records() {
  return server::frame_record(R"({"kind":"header"})") + server::frame_record(R"({"seq":0})") +
         server::frame_record(R"({"seq":1,"last":true})");
}

TEST(JournalFrames, EveryCutIntoTheLastRecordReadsAsTornAndKeepsTheOthers) {
  const std::string whole = three_records();
  const auto full = server::scan_journal(whole, "j");
  ASSERT_EQ(full.records.size(), 3u);
  EXPECT_EQ(full.valid_bytes, whole.size());
  EXPECT_EQ(full.torn_bytes, 0u);
  const std::size_t last_start =
      whole.size() - server::frame_record(R"({"seq":1,"last":true})").size();
  for (std::size_t cut = last_start + 1; cut < whole.size(); ++cut) {
    const auto s = server::scan_journal(std::string_view(whole).substr(0, cut), "j");
    EXPECT_EQ(s.records.size(), 2u) << cut;
    EXPECT_EQ(s.valid_bytes, last_start) << cut;
    EXPECT_EQ(s.torn_bytes, cut - last_start) << cut;
  }
  // A tail the filesystem extended with zeros before the data reached it is torn too.
  const auto zeros = server::scan_journal(whole + std::string(64, '\0'), "j");
  EXPECT_EQ(zeros.records.size(), 3u);
  EXPECT_EQ(zeros.torn_bytes, 64u);
}

TEST(JournalFrames, AFlippedByteBeforeTheEndIsRefusedAndAtTheEndIsTorn) {
  const std::string whole = three_records();
  std::string middle = whole;
  middle[8 + 3] ^= 0x20;  // inside the first record's payload
  EXPECT_THROW(server::scan_journal(middle, "j"), server::JournalError);
  try {
    server::scan_journal(middle, "j");
  } catch (const server::JournalError& e) {
    EXPECT_NE(std::string(e.what()).find("record 0 at byte 0 is corrupt"), std::string::npos)
        << e.what();
  }
  std::string last = whole;
  last[whole.size() - 2] ^= 0x20;
  const auto s = server::scan_journal(last, "j");
  EXPECT_EQ(s.records.size(), 2u);
  EXPECT_GT(s.torn_bytes, 0u);
}

TEST(JournalFrames, ASavesJournalSectionReadsBackExactly) {
  scenario::ScenarioDoc doc =
      scenario::parse_scenario(server::read_text_file(source_path("scenarios/base-crew.scn")), "s");
  const server::JournalPosition p{"0123456789abcdef", 42, 1234, 0.1 + 0.2, true, 1.0 / 3.0};
  server::set_journal_section(doc, &p);
  server::set_journal_section(doc, &p);  // replaces, never adds a second
  const auto back = scenario::parse_scenario(scenario::write_scenario(doc), "s");
  ASSERT_TRUE(server::journal_section(back).has_value());
  EXPECT_EQ(*server::journal_section(back), p);
  scenario::ScenarioDoc none = back;
  server::set_journal_section(none, nullptr);
  EXPECT_FALSE(server::journal_section(none).has_value());
}

// ---- over the sockets ----------------------------------------------------------------------

const std::string& crew_scenario() {
  static const std::string path = source_path("scenarios/base-crew.scn");
  return path;
}

ServerProcess serve_scenario(const fs::path& dir, const std::string& scenario,
                             std::vector<std::string> extra, const fs::path& output = {}) {
  std::vector<std::string> args = {"--state-dir",        (dir / "state").string(),
                                   "--admin-token-file", (dir / "token").string(),
                                   "--scenario",         scenario,
                                   "--log-level",        "info"};
  args.insert(args.end(), extra.begin(), extra.end());
  return ServerProcess(DRM1_SERVER_BINARY, dir / "port", args,
                       output.empty() ? dir / "server.log" : output);
}

ServerProcess serve(const fs::path& dir, std::vector<std::string> extra,
                    const fs::path& output = {}) {
  extra.insert(extra.end(), {"--autosave", "0"});
  return serve_scenario(dir, crew_scenario(), std::move(extra), output);
}

// `drm1-server replay` of the crew scenario and `journal`, with more `options`.
ProcessRun replay(const fs::path& journal, const std::string& options) {
  return run_to_end(std::string(DRM1_SERVER_BINARY) + " replay --scenario " + crew_scenario() +
                    " --journal " + journal.string() + options);
}

fs::path journal_of(const fs::path& dir) {
  return dir / "state" / "main" / server::kJournalFile;
}

std::string file_text(const fs::path& p) {
  return server::read_text_file(p.string());
}

bool has_vessel(const json& list, const std::string& name) {
  for (const json& v : list["vessels"])
    if (v["name"] == name) return true;
  return false;
}

// A save's world without its journal position: what a replay's --save writes.
std::string world_of_save(const fs::path& save) {
  scenario::ScenarioDoc doc = scenario::parse_scenario(file_text(save), save.string());
  server::set_journal_section(doc, nullptr);
  return scenario::write_scenario(doc);
}

// Waits for `ticks` more ticks of the mission (on its state messages: subscribe first).
void wait_ticks(MessageClient& c, std::int64_t ticks) {
  const std::int64_t until = c.request({{"type", "snapshot"}})["tick"].get<std::int64_t>() + ticks;
  ASSERT_TRUE(c.wait_for(
      [&](const json& j) { return j["type"] == "state" && j["tick"].get<std::int64_t>() >= until; },
      30s));
}

void expect_ok(MessageClient& c, const json& m) {
  const json r = c.request(m);
  ASSERT_EQ(r["type"], "ok") << m << " -> " << r;
}

json spawn_crate(const std::string& name) {
  return {{"type", "spawn"},
          {"class", "DRM1_crate"},
          {"name", name},
          {"config", "MASS 400\nSIZE 1 1 0.5"},
          {"near", {{"vessel", "habitat1"}, {"offset_m", {12.0, 0.0, 3.0}}}}};
}

// Ride out of habitat1 and claimed by alice.
void walk_out(MessageClient& alice) {
  expect_ok(alice, {{"type", "claim"}, {"vessel", "habitat1"}});
  expect_ok(alice, {{"type", "key"}, {"vessel", "habitat1"}, {"key", "p"}});
  expect_ok(alice, {{"type", "eva"}, {"vessel", "habitat1"}, {"name", "Ride"}});
  ASSERT_TRUE(alice.wait_for(
      [](const json& j) { return j["type"] == "event" && j["event"] == "eva"; }, 10s));
  expect_ok(alice, {{"type", "claim"}, {"vessel", "Ride"}});
}

TEST(Journal, AServedMissionWithSeveralClientsAndItsReplayEndInTheSameWorld) {
  const auto dir = fresh_test_dir("drm1-journal-replay", kAdminToken);
  {
    ServerProcess server = serve(dir, {"--journal-sync", "everysec"});
    const auto port = server.port();
    ASSERT_NE(port, 0) << file_text(dir / "server.log");
    LineClient root(port), alice(port), bob(port);
    root.hello("root", {{"token", kAdminToken}});
    alice.hello("alice");
    bob.hello("bob");
    walk_out(alice);
    expect_ok(alice, {{"type", "control"}, {"vessel", "Ride"}, {"walk", {{"forward", 1}}}});
    expect_ok(bob, {{"type", "claim"}, {"vessel", "habitat2"}});
    expect_ok(bob, {{"type", "key"}, {"vessel", "habitat2"}, {"key", "p"}});
    // Far more warp than a walking walker allows: the busy budget, measured in wall time,
    // decides each tick's advance, and the journal has to say what it was.
    expect_ok(root, {{"type", "warp"}, {"factor", 100000}});
    expect_ok(root, spawn_crate("crate1"));
    ASSERT_TRUE(root.wait_for(
        [](const json& j) {
          return j["type"] == "event" && j["vessel"] == "crate1" &&
                 (j["event"] == "touchdown" || j["event"] == "crash");
        },
        60s));
    expect_ok(
        alice,
        {{"type", "control"}, {"vessel", "Ride"}, {"walk", {{"forward", 0.5}, {"turn", 0.3}}}});
    expect_ok(root, {{"type", "warp"}, {"factor", 3.7}});
    expect_ok(root,
              {{"type", "subscribe"}, {"vessels", {"Ride"}}, {"rate", 50}, {"fields", {"status"}}});
    wait_ticks(root, 20);
    // A load is journalled with the text it loaded: the save is overwritten before the end.
    expect_ok(root, {{"type", "save"}, {"name", "before"}});
    expect_ok(bob, {{"type", "key"}, {"vessel", "habitat2"}, {"key", "p"}});
    wait_ticks(root, 10);
    expect_ok(root, {{"type", "load"}, {"name", "before"}});
    wait_ticks(root, 10);
    expect_ok(root, {{"type", "save"}, {"name", "before"}});
    expect_ok(root, {{"type", "pause"}});
    expect_ok(root, {{"type", "resume"}});
    expect_ok(bob, {{"type", "key"}, {"vessel", "habitat2"}, {"key", "p"}});
    wait_ticks(root, 20);
    ASSERT_EQ(server.stop(SIGTERM, 20s), 0);
  }
  const auto scan = server::read_journal(journal_of(dir));
  EXPECT_EQ(scan.torn_bytes, 0u);
  std::map<std::string, int> kinds;
  std::set<std::string> senders;
  for (const json& r : scan.records) {
    ++kinds[r.value("kind", "")];
    if (r.value("kind", "") == "command") senders.insert(r["by"].get<std::string>());
  }
  EXPECT_EQ(kinds["header"], 1);
  EXPECT_GE(kinds["command"], 11);
  EXPECT_GE(kinds["advance"], 1) << "no tick ran other than the nominal one: the test misses "
                                    "what the journal records of wall time";
  EXPECT_EQ(senders, (std::set<std::string>{"alice", "bob", "root"}));

  const auto replayed = dir / "replayed.scn";
  const ProcessRun run = replay(journal_of(dir), " --save " + replayed.string() + " --report " +
                                                     (dir / "replay.json").string());
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const std::string live = world_of_save(dir / "state" / "main" / "autosave.scn");
  const std::string again = file_text(replayed);
  EXPECT_EQ(again, live) << "the replay differs from the served mission";
  const json report = json::parse(file_text(dir / "replay.json"));
  EXPECT_TRUE(has_vessel(report, "crate1"));
  EXPECT_TRUE(has_vessel(report, "Ride"));
  // The comparison can tell worlds apart: the same replay stopped a second short is another.
  const double end_s = report["mission_time_s"].get<double>();
  const auto early = dir / "early.scn";
  ASSERT_EQ(replay(journal_of(dir),
                   " --until " + std::to_string(end_s - 1.0) + " --save " + early.string())
                .exit_code,
            0);
  EXPECT_NE(file_text(early), live);
  fs::remove_all(dir);
}

TEST(Journal, AnOkUnderJournalSyncAlwaysSurvivesSigkillAndResume) {
  const auto dir = fresh_test_dir("drm1-journal-kill", kAdminToken);
  {
    ServerProcess server = serve(dir, {"--journal-sync", "always"});
    const auto port = server.port();
    ASSERT_NE(port, 0) << file_text(dir / "server.log");
    LineClient root(port), alice(port);
    root.hello("root", {{"token", kAdminToken}});
    alice.hello("alice");
    walk_out(alice);
    // The save holds the airlock open and no crate; the journal after it holds the rest.
    expect_ok(root, {{"type", "save"}, {"name", "mid"}});
    expect_ok(root, spawn_crate("crate1"));
    expect_ok(alice, {{"type", "key"}, {"vessel", "habitat1"}, {"key", "p"}});
    EXPECT_EQ(server.stop(SIGKILL, 5s), 128 + SIGKILL);
  }
  const auto log = dir / "resume.log";
  ServerProcess resumed = serve(dir, {"--resume", "--journal-sync", "always"}, log);
  const auto port = resumed.port();
  ASSERT_NE(port, 0) << file_text(log);
  LineClient c(port);
  c.hello("carol");
  const json list = c.request({{"type", "list"}});
  EXPECT_TRUE(has_vessel(list, "crate1")) << list;
  EXPECT_TRUE(has_vessel(list, "Ride")) << list;
  EXPECT_EQ(c.request({{"type", "crew"}, {"vessel", "habitat1"}})["airlock_open"], false)
      << "the key acknowledged just before the kill is lost";
  EXPECT_EQ(resumed.stop(SIGTERM, 20s), 0);
  const std::string said = file_text(log);
  EXPECT_NE(said.find("resumed from mid.scn and its journal"), std::string::npos) << said;
  fs::remove_all(dir);
}

const std::string& tutorial() {
  static const std::string path = source_path("scenarios/deorbit-autopilot.scn");
  return path;
}

// The tutorial's landing begun by `root` (q, u, warp 100000, all acknowledged), with the
// lander's status streamed at `rate`.
void begin_the_landing(MessageClient& root, double rate) {
  root.hello("root", {{"token", kAdminToken}});
  expect_ok(root, {{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "q"}});
  expect_ok(root, {{"type", "key"}, {"vessel", "cargo_lander1"}, {"key", "u"}});
  expect_ok(root, {{"type", "warp"}, {"factor", 100000}});
  expect_ok(root, {{"type", "subscribe"},
                   {"vessels", {"cargo_lander1"}},
                   {"rate", rate},
                   {"fields", {"status"}}});
}

// Waits for the resumed server's lander to be down, and finds it landed on target.
void expect_it_lands_on_target(MessageClient& c, const fs::path& log) {
  expect_ok(c, {{"type", "subscribe"},
                {"vessels", {"cargo_lander1"}},
                {"rate", 10},
                {"fields", {"status"}}});
  ASSERT_TRUE(c.wait_for(
      [](const json& j) {
        return j["type"] == "state" &&
               (j["vessels"][0]["status"] == "landed" || j["vessels"][0]["status"] == "crashed");
      },
      240s))
      << file_text(log);
  const json v = c.request({{"type", "snapshot"}, {"vessels", {"cargo_lander1"}}})["vessels"][0];
  EXPECT_EQ(v["status"], "landed") << v;
  EXPECT_LT(v["touchdown"]["miss_m"].get<double>(), 100.0) << v;
  EXPECT_LT(v["touchdown"]["v_vertical_mps"].get<double>(), 2.0) << v;
}

// The flight software's state is in the save and the journal brings the mission on from it: a
// lander killed under its parachutes lands on target once resumed.
TEST(Journal, ALanderKilledUnderItsParachutesLandsOnTargetAfterResume) {
  const auto dir = fresh_test_dir("drm1-journal-edl", kAdminToken);
  {
    ServerProcess server =
        serve_scenario(dir, tutorial(), {"--autosave", "0.5", "--journal-sync", "always"});
    const auto port = server.port();
    ASSERT_NE(port, 0) << file_text(dir / "server.log");
    LineClient root(port);
    begin_the_landing(root, 2);
    const auto chutes = root.wait_for(
        [](const json& j) {
          return j["type"] == "event" && j["vessel"] == "cargo_lander1" &&
                 (j["event"] == "parachutes_deploy" || j["event"] == "crash");
        },
        240s);
    ASSERT_TRUE(chutes);
    ASSERT_EQ((*chutes)["event"], "parachutes_deploy");
    EXPECT_EQ(server.stop(SIGKILL, 5s), 128 + SIGKILL);
  }
  ServerProcess resumed = serve_scenario(dir, tutorial(), {"--resume"}, dir / "resume.log");
  const auto port = resumed.port();
  ASSERT_NE(port, 0) << file_text(dir / "resume.log");
  LineClient c(port);
  c.hello("carol");
  const json before = c.request({{"type", "snapshot"}, {"vessels", {"cargo_lander1"}}});
  EXPECT_EQ(before["vessels"][0]["status"], "flying") << before;
  expect_it_lands_on_target(c, dir / "resume.log");
  EXPECT_EQ(resumed.stop(SIGTERM, 20s), 0);
  EXPECT_NE(file_text(dir / "resume.log").find("and its journal"), std::string::npos);
  fs::remove_all(dir);
}

// Twenty kills spread over a landing at warp, each at a tick further on (the first ones just
// after the acknowledged q, u and warp, the last ones under the parachutes or on the ground):
// every resumed mission lands on target.
TEST(Journal, ALandingKilledAtTwentyTicksLandsOnTargetAfterEveryResume) {
  for (int kill = 0; kill < 20; ++kill) {
    SCOPED_TRACE("killed at tick " + std::to_string(4 + 2 * kill));
    const auto dir = fresh_test_dir("drm1-journal-kills", kAdminToken);
    {
      ServerProcess server =
          serve_scenario(dir, tutorial(), {"--autosave", "0.2", "--journal-sync", "always"});
      const auto port = server.port();
      ASSERT_NE(port, 0) << file_text(dir / "server.log");
      LineClient root(port);
      begin_the_landing(root, 50);
      ASSERT_TRUE(root.wait_for(
          [&](const json& j) {
            return j["type"] == "state" && j["tick"].get<int>() >= 4 + 2 * kill;
          },
          60s));
      ASSERT_EQ(server.stop(SIGKILL, 5s), 128 + SIGKILL);
    }
    ServerProcess resumed = serve_scenario(dir, tutorial(), {"--resume"}, dir / "resume.log");
    const auto port = resumed.port();
    ASSERT_NE(port, 0) << file_text(dir / "resume.log");
    LineClient c(port);
    c.hello("carol");
    expect_it_lands_on_target(c, dir / "resume.log");
    EXPECT_EQ(resumed.stop(SIGTERM, 20s), 0);
    fs::remove_all(dir);
  }
}

TEST(Journal, ATornLastRecordIsDroppedWithAWarningAndACorruptOneIsRefused) {
  const auto dir = fresh_test_dir("drm1-journal-torn", kAdminToken);
  {
    ServerProcess server = serve(dir, {});
    const auto port = server.port();
    ASSERT_NE(port, 0) << file_text(dir / "server.log");
    LineClient root(port), alice(port);
    root.hello("root", {{"token", kAdminToken}});
    alice.hello("alice");
    walk_out(alice);
    expect_ok(root, spawn_crate("crate1"));
    ASSERT_EQ(server.stop(SIGTERM, 20s), 0);
  }
  fs::remove(dir / "state" / "main" / "autosave.scn");  // resume from the journal alone
  const auto journal = journal_of(dir);
  const auto whole = fs::file_size(journal);
  fs::resize_file(journal, whole - 3);  // a power cut in the middle of the last record
  {
    const auto log = dir / "torn.log";
    ServerProcess resumed = serve(dir, {"--resume"}, log);
    const auto port = resumed.port();
    ASSERT_NE(port, 0) << file_text(log);
    LineClient c(port);
    c.hello("carol");
    EXPECT_TRUE(has_vessel(c.request({{"type", "list"}}), "crate1"));
    EXPECT_TRUE(has_vessel(c.request({{"type", "list"}}), "Ride"));
    EXPECT_EQ(resumed.stop(SIGTERM, 20s), 0);
    const std::string said = file_text(log);
    EXPECT_NE(said.find("dropped a torn last record"), std::string::npos) << said;
  }
  // The resumed mission cut the torn bytes off before it went on: the journal reads whole.
  EXPECT_EQ(server::read_journal(journal).torn_bytes, 0u);

  // One byte changed inside the second record, with records after it.
  std::string bytes = file_text(journal);
  const std::uint32_t header_len = static_cast<unsigned char>(bytes[0]) |
                                   static_cast<unsigned char>(bytes[1]) << 8 |
                                   static_cast<unsigned char>(bytes[2]) << 16;
  bytes[8 + header_len + 8 + 2] ^= 0x01;
  std::ofstream(journal, std::ios::binary | std::ios::trunc) << bytes;
  const auto log = dir / "corrupt.log";
  ServerProcess refused = serve(dir, {"--resume"}, log);
  EXPECT_EQ(refused.stop(0, 10s), 1);
  EXPECT_NE(
      file_text(log).find("record 1 at byte " + std::to_string(8 + header_len) + " is corrupt"),
      std::string::npos)
      << file_text(log);
  const ProcessRun refused_replay = replay(journal, "");
  EXPECT_EQ(refused_replay.exit_code, 4) << refused_replay.output;
  EXPECT_NE(refused_replay.output.find("is corrupt"), std::string::npos) << refused_replay.output;
  fs::remove_all(dir);
}

TEST(Journal, BadJournalOptionsAndFilesGetTheirOwnExitCodes) {
  const auto dir = fresh_test_dir("drm1-journal-bad", kAdminToken);
  ServerProcess sometimes = serve(dir, {"--journal-sync", "sometimes"});
  EXPECT_EQ(sometimes.stop(0, 10s), 2);
  EXPECT_NE(file_text(dir / "server.log").find("--journal-sync must be always, everysec or no"),
            std::string::npos);
  const std::string binary = DRM1_SERVER_BINARY;
  EXPECT_EQ(run_to_end(binary + " replay --scenario " + crew_scenario()).exit_code, 2);
  // A scenario is no journal.
  const ProcessRun not_journal = replay(crew_scenario(), "");
  EXPECT_EQ(not_journal.exit_code, 4) << not_journal.output;
  EXPECT_EQ(replay(dir / "nowhere.drm1j", "").exit_code, 1);
  {
    ServerProcess server = serve(dir, {});
    ASSERT_NE(server.port(), 0) << file_text(dir / "server.log");
    ASSERT_EQ(server.stop(SIGTERM, 20s), 0);
  }
  const ProcessRun other = run_to_end(binary + " replay --scenario " + tutorial() + " --journal " +
                                      journal_of(dir).string());
  EXPECT_EQ(other.exit_code, 4) << other.output;
  EXPECT_NE(other.output.find("recorded from another scenario"), std::string::npos) << other.output;
  EXPECT_EQ(replay(journal_of(dir), " --until -1").exit_code, 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace drm1::test
