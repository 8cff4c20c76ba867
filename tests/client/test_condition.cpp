// Conditions evaluated over JSON telemetry as the server streams it: numbers, strings, events,
// unknown values, and/or/not; log interpolation and failure explanations.
#include <gtest/gtest.h>

#include "client_cli/bot.hpp"
#include "client_cli/telemetry.hpp"

using namespace drm1::client;
using namespace drm1::client::bot;

namespace {

Condition cond(const std::string& text) { return parse("assert " + text + "\n", {}, "c").statements.at(0).condition; }

Telemetry orbiting() {
  Telemetry tm;
  tm.update({{"type", "state"}, {"tick", 40000}, {"t", 800.0}, {"mjd", 54613.13}, {"warp", 100},
             {"warp_requested", 100}, {"paused", false},
             {"vessels", {{{"name", "cargo_lander1"}, {"status", "orbiting"}, {"lat_deg", 2.66}, {"alt_m", 197559.2},
                           {"target", {{"name", "Isidis Highlands DRM1 base"}, {"lat_deg", 2.59}}},
                           {"events", json::array()}}}}});
  return tm;
}

}  // namespace

TEST(Condition, ComparesNumbersFromTheStream) {
  const Telemetry tm = orbiting();
  EXPECT_TRUE(evaluate(cond("cargo_lander1.lat_deg >= 1.5"), tm));
  EXPECT_FALSE(evaluate(cond("cargo_lander1.lat_deg < 1.5"), tm));
  EXPECT_TRUE(evaluate(cond("cargo_lander1.lat_deg >= cargo_lander1.target.lat_deg"), tm));
  EXPECT_TRUE(evaluate(cond("cargo_lander1.alt_m > 197559"), tm));
  EXPECT_TRUE(evaluate(cond("t == 800"), tm));
  EXPECT_TRUE(evaluate(cond("tick >= 40000"), tm));
  EXPECT_TRUE(evaluate(cond("warp == 100"), tm));
  EXPECT_TRUE(evaluate(cond("paused == false"), tm));
  EXPECT_TRUE(evaluate(cond("1.5 < cargo_lander1.lat_deg"), tm));
}

TEST(Condition, StringsCompareForEquality) {
  const Telemetry tm = orbiting();
  EXPECT_TRUE(evaluate(cond("cargo_lander1.status == orbiting"), tm));
  EXPECT_TRUE(evaluate(cond("cargo_lander1.status == \"orbiting\""), tm));
  EXPECT_TRUE(evaluate(cond("cargo_lander1.status != landed"), tm));
  EXPECT_FALSE(evaluate(cond("cargo_lander1.status == landed"), tm));
  EXPECT_TRUE(evaluate(cond("cargo_lander1.target.name == \"Isidis Highlands DRM1 base\""), tm));
  // A number never equals a string, and a string is not "not equal" to a number either.
  EXPECT_FALSE(evaluate(cond("cargo_lander1.status == 5"), tm));
  EXPECT_FALSE(evaluate(cond("cargo_lander1.status != 5"), tm));
}

TEST(Condition, UnknownValuesMakeAComparisonFalse) {
  const Telemetry tm = orbiting();
  EXPECT_FALSE(evaluate(cond("cargo_lander1.touchdown.miss_m < 100"), tm));
  EXPECT_FALSE(evaluate(cond("cargo_lander1.touchdown.miss_m >= 100"), tm));
  EXPECT_FALSE(evaluate(cond("nobody.alt_m < 1e9"), tm));
  EXPECT_TRUE(evaluate(cond("not cargo_lander1.touchdown.miss_m < 100"), tm));
  EXPECT_EQ(explain(cond("cargo_lander1.touchdown.miss_m < 100"), tm), "cargo_lander1.touchdown.miss_m = unknown");
}

TEST(Condition, EventsFromEventMessagesAndFromTheRecord) {
  Telemetry tm = orbiting();
  EXPECT_FALSE(evaluate(cond("event cargo_lander1 deorbit_burn_start"), tm));
  tm.update({{"type", "event"}, {"vessel", "cargo_lander1"}, {"event", "deorbit_burn_start"}, {"t", 4882.9}, {"tick", 244145}});
  EXPECT_TRUE(evaluate(cond("event cargo_lander1 deorbit_burn_start"), tm));
  EXPECT_FALSE(evaluate(cond("event other deorbit_burn_start"), tm));
  EXPECT_DOUBLE_EQ(*tm.time(), 4882.9);
  // A bot that joins late still sees events in the vessel's record.
  tm.update({{"type", "state"}, {"tick", 374500}, {"t", 7490.0},
             {"vessels", {{{"name", "cargo_lander1"}, {"status", "landed"},
                           {"events", {{{"t_s", 7490.0}, {"event", "touchdown"}}}},
                           {"touchdown", {{"miss_m", 0.03}}}}}}});
  EXPECT_TRUE(evaluate(cond("event cargo_lander1 touchdown"), tm));
  EXPECT_TRUE(evaluate(cond("event cargo_lander1 touchdown and cargo_lander1.touchdown.miss_m < 100"), tm));
  EXPECT_TRUE(evaluate(cond("event cargo_lander1 crash or event cargo_lander1 touchdown"), tm));
  EXPECT_FALSE(evaluate(cond("event cargo_lander1 crash or cargo_lander1.status == crashed"), tm));
  EXPECT_TRUE(evaluate(cond("not event cargo_lander1 crash"), tm));
  EXPECT_EQ(explain(cond("event cargo_lander1 crash or cargo_lander1.touchdown.miss_m < 1"), tm),
            "event cargo_lander1 crash not seen, cargo_lander1.touchdown.miss_m = 0.03");
  // The record is replaced by each state message, and array elements can be named.
  EXPECT_TRUE(evaluate(cond("cargo_lander1.events.0.event == touchdown"), tm));
  EXPECT_FALSE(evaluate(cond("cargo_lander1.lat_deg > 0"), tm));
}

TEST(Condition, AndBindsTighterThanOr) {
  const Telemetry tm = orbiting();
  // (false and true) or true
  EXPECT_TRUE(evaluate(cond("t < 0 and t > 0 or warp == 100"), tm));
  // true and (false or ...) is not how it reads: (true and false) or false
  EXPECT_FALSE(evaluate(cond("warp == 100 and t < 0 or t > 1e9"), tm));
}

TEST(Condition, LogInterpolation) {
  const Telemetry tm = orbiting();
  const auto text = parse("log lat {cargo_lander1.lat_deg:1}, alt {cargo_lander1.alt_m:0} m, {cargo_lander1.status}, "
                          "t {t}, miss {cargo_lander1.touchdown.miss_m}\n",
                          {}, "l")
                        .statements.at(0)
                        .text;
  EXPECT_EQ(interpolate(text, tm), "lat 2.7, alt 197559 m, orbiting, t 800, miss ?");
  const json x = 0.0332594652;
  EXPECT_EQ(format_value(&x), "0.0332594652");
  EXPECT_EQ(format_value(&x, 2), "0.03");
}
