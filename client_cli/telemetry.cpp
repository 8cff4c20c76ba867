// Telemetry: how server messages update the client's picture, and how references resolve.
#include "client_cli/telemetry.hpp"

#include <array>
#include <charconv>
#include <string>

namespace drm1::client {

namespace {

constexpr std::array<std::string_view, 6> kGlobals = {"t", "tick", "mjd", "warp", "warp_requested",
                                                      "paused"};

}  // namespace

bool is_global_name(std::string_view name) {
  for (auto g : kGlobals)
    if (g == name) return true;
  return false;
}

const json* lookup_path(const json& root, std::string_view path) {
  const json* cur = &root;
  while (!path.empty()) {
    const auto dot = path.find('.');
    const std::string_view seg = path.substr(0, dot);
    path = dot == std::string_view::npos ? std::string_view{} : path.substr(dot + 1);
    if (cur->is_object()) {
      auto it = cur->find(seg);
      if (it == cur->end()) return nullptr;
      cur = &*it;
    } else if (cur->is_array()) {
      std::size_t index = 0;
      const auto [end, ec] = std::from_chars(seg.data(), seg.data() + seg.size(), index);
      if (ec != std::errc{} || end != seg.data() + seg.size() || index >= cur->size()) return nullptr;
      cur = &(*cur)[index];
    } else {
      return nullptr;
    }
  }
  return cur;
}

std::pair<std::string, std::string> split_reference(std::string_view ref) {
  const auto dot = ref.find('.');
  if (dot == std::string_view::npos) return {std::string{}, std::string(ref)};
  return {std::string(ref.substr(0, dot)), std::string(ref.substr(dot + 1))};
}

void Telemetry::update(const json& message) {
  if (!message.is_object()) return;
  const std::string type = message.value("type", std::string{});
  // Every message that describes the mission carries the tick and mission time it is from.
  for (const char* key : {"tick", "t"}) {
    auto it = message.find(key);
    if (it != message.end() && it->is_number()) globals_[key] = *it;
  }
  // A `snapshot` reply is one state body; a `list` reply (with `bases`) carries only names.
  const bool snapshot = type == "ok" && message.contains("mjd") && message.contains("vessels") &&
                        !message.contains("bases");
  if (type == "state" || type == "welcome" || snapshot) {
    for (const char* key : {"mjd", "warp", "warp_requested", "paused"}) {
      auto it = message.find(key);
      if (it != message.end() && !it->is_null()) globals_[key] = *it;
    }
  }
  if (type == "notice") {
    for (const char* key : {"warp", "paused"}) {
      auto it = message.find(key);
      if (it != message.end() && !it->is_null()) globals_[key] = *it;
    }
  }
  // A `state` message, or a `snapshot` reply (one state body), carries vessel records.
  if (type == "state" || snapshot) {
    auto vs = message.find("vessels");
    if (vs != message.end() && vs->is_array()) {
      for (const auto& v : *vs) {
        if (!v.is_object() || !v.contains("name") || !v["name"].is_string()) continue;
        const std::string name = v["name"].get<std::string>();
        if (auto ev = v.find("events"); ev != v.end() && ev->is_array())
          for (const auto& e : *ev)
            if (e.is_object() && e.contains("event") && e["event"].is_string())
              events_[name].insert(e["event"].get<std::string>());
        vessels_[name] = v;
      }
    }
  }
  if (type == "event" && message.contains("vessel") && message["vessel"].is_string() &&
      message.contains("event") && message["event"].is_string())
    events_[message["vessel"].get<std::string>()].insert(message["event"].get<std::string>());
}

std::optional<double> Telemetry::time() const {
  auto it = globals_.find("t");
  if (it == globals_.end() || !it->is_number()) return std::nullopt;
  return it->get<double>();
}

const json* Telemetry::vessel(std::string_view name) const {
  auto it = vessels_.find(name);
  return it == vessels_.end() ? nullptr : &it->second;
}

const json* Telemetry::lookup(std::string_view ref) const {
  const auto [vessel_name, path] = split_reference(ref);
  if (vessel_name.empty()) {
    auto it = globals_.find(path);
    return it == globals_.end() ? nullptr : &*it;
  }
  const json* v = vessel(vessel_name);
  return v ? lookup_path(*v, path) : nullptr;
}

bool Telemetry::has_event(std::string_view vessel_name, std::string_view event) const {
  auto it = events_.find(vessel_name);
  return it != events_.end() && it->second.find(event) != it->second.end();
}

}  // namespace drm1::client
