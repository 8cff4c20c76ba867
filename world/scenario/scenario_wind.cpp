// Reading and writing the environment's `Wind` line.
#include "world/scenario/scenario_wind.hpp"

#include <algorithm>
#include <charconv>
#include <cstdint>
#include <vector>

#include "world/mars/climate_wind.hpp"
#include "world/world.hpp"

namespace drm1::scenario {
namespace {

constexpr double kMaxGustScale = 10.0;

template <class T>
bool read_whole(std::string_view word, T& out) {
  const auto [end, ec] = std::from_chars(word.data(), word.data() + word.size(), out);
  return ec == std::errc() && end == word.data() + word.size();
}

std::string shortest(double v) {
  char buf[32];
  const auto [end, ec] = std::to_chars(buf, buf + sizeof buf, v);
  return ec == std::errc() ? std::string(buf, end) : std::string("1");
}

}  // namespace

std::unique_ptr<mars::WindModel> wind_from_line(const Line& line, double epoch_mjd,
                                                std::uint64_t world_seed,
                                                std::string_view file_name) {
  const auto fail = [&](const std::string& why) {
    throw ScenarioError(std::string(file_name), line.line_no,
                        "Wind: " + why +
                            "; expected 'calm' or 'climate [SEED [GUST_SCALE]]', e.g. "
                            "'Wind climate 42'");
  };
  const std::vector<std::string_view> w = words(line.value);
  if (w.empty()) fail("no model named");
  if (key_equals(w[0], "scaled")) {
    // scaled FACTOR <model>: another model's wind times a factor (the Monte Carlo's).
    double factor = 0.0;
    if (w.size() < 3 || !read_whole(w[1], factor) || !(factor >= 0.0 && factor <= kMaxGustScale))
      fail("'scaled' takes a factor in [0, 10] and a model");
    Line inner = line;
    inner.value =
        std::string(line.value.substr(static_cast<std::size_t>(w[2].data() - line.value.data())));
    return std::make_unique<mars::ScaledWind>(
        wind_from_line(inner, epoch_mjd, world_seed, file_name), factor);
  }
  if (key_equals(w[0], "calm")) {
    if (w.size() > 1) fail("'calm' takes nothing after it");
    return std::make_unique<mars::CalmWind>();
  }
  if (!key_equals(w[0], "climate")) fail("unknown model '" + std::string(w[0]) + "'");
  if (w.size() > 3) fail("too many values");
  std::uint64_t seed = world_seed;
  if (w.size() > 1 && !read_whole(w[1], seed))
    fail("the seed '" + std::string(w[1]) + "' is not a whole number >= 0");
  double gust = 1.0;
  if (w.size() > 2 && (!read_whole(w[2], gust) || !(gust >= 0.0 && gust <= kMaxGustScale)))
    fail("the gust scale '" + std::string(w[2]) + "' is not a number in [0, 10]");
  return std::make_unique<mars::ClimateWind>(epoch_mjd, seed, gust);
}

std::optional<std::string> wind_line_value(const mars::WindModel& wind) {
  if (dynamic_cast<const mars::CalmWind*>(&wind)) return std::string("calm");
  if (const auto* c = dynamic_cast<const mars::ClimateWind*>(&wind)) {
    std::string v = "climate " + std::to_string(c->seed());
    if (c->gust_scale() != 1.0) v += " " + shortest(c->gust_scale());
    return v;
  }
  if (const auto* s = dynamic_cast<const mars::ScaledWind*>(&wind)) {
    const auto inner = wind_line_value(s->inner());
    if (!inner) return std::nullopt;
    return "scaled " + shortest(s->factor()) + " " + *inner;
  }
  return std::nullopt;
}

void apply_wind_line(World& world, const ScenarioDoc& doc, std::string_view file_name) {
  const Line* found = nullptr;
  for (const Line& line : doc.environment_extra) {
    if (!key_equals(line.key, kWindKey)) continue;
    if (found)
      throw ScenarioError(
          std::string(file_name), line.line_no,
          "Wind given twice in the environment: first at line " + std::to_string(found->line_no));
    found = &line;
  }
  if (found)
    world.set_wind(
        wind_from_line(*found, world.frames().epoch_mjd(), world.options().seed, file_name));
}

void capture_wind_line(const World& world, ScenarioDoc& doc) {
  auto& env = doc.environment_extra;
  const auto it = std::find_if(env.begin(), env.end(),
                               [](const Line& l) { return key_equals(l.key, kWindKey); });
  const std::optional<std::string> value = wind_line_value(world.wind());
  if (!value) {
    if (it != env.end()) env.erase(it);
    return;
  }
  if (it != env.end()) {
    it->value = *value;
    return;
  }
  if (*value != "calm") env.push_back({std::string(kWindKey), *value, 0});
}

}  // namespace drm1::scenario
