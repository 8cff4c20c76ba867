// The environment's `Wind` line: which wind model a scenario's world flies in, and back.
//   Wind calm                          still air (also what a scenario without the line gets)
//   Wind climate [SEED [GUST_SCALE]]   mars::ClimateWind; SEED (integer >= 0) draws the weather,
//                                      the world's seed when left out; GUST_SCALE (0..10,
//                                      default 1) multiplies plumes and turbulence
//   Wind scaled FACTOR <model>          another model's wind times FACTOR (0..10): the Monte
//                                      Carlo's dispersed climate wind
#pragma once

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "world/mars/wind.hpp"
#include "world/scenario/scenario_text.hpp"

namespace drm1 {
class World;
}

namespace drm1::scenario {

/// The key, as written back (read ignoring case).
inline constexpr std::string_view kWindKey = "Wind";

/// The model a `Wind` line names for a world whose epoch is `epoch_mjd`; throws ScenarioError
/// (file, line) for a value it cannot read.
std::unique_ptr<mars::WindModel> wind_from_line(const Line& line, double epoch_mjd,
                                                std::uint64_t world_seed,
                                                std::string_view file_name);

/// The `Wind` value that stands for a model ("calm", "climate 42", "climate 42 0.5"); nothing
/// for a model no scenario line names (the Monte Carlo's dispersion wind).
std::optional<std::string> wind_line_value(const mars::WindModel& wind);

/// Sets the world's wind from the document's `Wind` line, if it has one (else it stays calm).
void apply_wind_line(World& world, const ScenarioDoc& doc, std::string_view file_name);

/// Writes the world's wind into a captured document's environment: the `Wind` line is updated
/// where it stands (its key's case kept), added for a wind other than calm, removed for a model
/// no line can name.
void capture_wind_line(const World& world, ScenarioDoc& doc);

}  // namespace drm1::scenario
