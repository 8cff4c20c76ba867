// Readable forms of server messages. Fields a message lacks are left out, never invented.
#include "client_cli/format.hpp"

#include <cstdio>

namespace drm1::client {

using nlohmann::json;

namespace {

std::string num(const json& v, const char* key, int decimals) {
  auto it = v.find(key);
  if (it == v.end() || !it->is_number()) return {};
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, it->get<double>());
  return buf;
}

std::string str(const json& v, const char* key) {
  auto it = v.find(key);
  if (it == v.end()) return {};
  if (it->is_string()) return it->get<std::string>();
  if (it->is_null()) return "-";
  return it->dump();
}

void field(std::string& out, const char* label, const std::string& value, const char* unit = "") {
  if (value.empty()) return;
  out += "  ";
  out += label;
  out += ' ';
  out += value;
  out += unit;
}

// "label: a b c" and a newline, for a reply's array of names, when it has one.
void name_list(std::string& out, const json& reply, const char* key, const char* label) {
  auto it = reply.find(key);
  if (it == reply.end() || !it->is_array()) return;
  out += label;
  for (const auto& m : *it) out += " " + (m.is_string() ? m.get<std::string>() : m.dump());
  out += "\n";
}

}  // namespace

std::string format_vessel_line(const json& v) {
  std::string out = str(v, "name");
  if (v.contains("class")) out += "  " + str(v, "class");
  if (v.contains("status")) out += "  " + str(v, "status");
  field(out, "lat", num(v, "lat_deg", 4), " deg");
  field(out, "lon", num(v, "lon_deg", 4), " deg");
  field(out, "alt", num(v, "alt_m", 0), " m");
  field(out, "agl", num(v, "agl_m", 0), " m");
  field(out, "v_vert", num(v, "v_vertical_mps", 1), " m/s");
  field(out, "v_horiz", num(v, "v_horizontal_mps", 1), " m/s");
  field(out, "mass", num(v, "mass_kg", 0), " kg");
  field(out, "propellant", num(v, "propellant_kg", 0), " kg");
  if (auto o = v.find("owner"); o != v.end() && o->is_string()) field(out, "owner", o->get<std::string>());
  return out;
}

std::string format_state(const json& state, bool details) {
  std::string out = "tick " + str(state, "tick") + "  t " + num(state, "t", 1) + " s";
  if (state.contains("mjd")) out += "  mjd " + num(state, "mjd", 6);
  if (state.contains("warp")) {
    out += "  warp " + str(state, "warp");
    if (state.contains("warp_requested")) out += " (requested " + str(state, "warp_requested") + ")";
  }
  if (state.value("paused", false)) out += "  PAUSED";
  out += "\n";
  auto vs = state.find("vessels");
  if (vs == state.end() || !vs->is_array()) return out;
  for (const auto& v : *vs) {
    out += format_vessel_line(v) + "\n";
    if (!details) continue;
    if (auto t = v.find("target"); t != v.end() && t->is_object())
      out += "    target " + str(*t, "name") + " (lat " + num(*t, "lat_deg", 3) + ", lon " + num(*t, "lon_deg", 3) + ")\n";
    if (auto e = v.find("elements"); e != v.end() && e->is_object())
      out += "    orbit a " + num(*e, "a_m", 0) + " m  e " + num(*e, "e", 5) + "  i " + num(*e, "i_deg", 2) + " deg\n";
    if (v.contains("release_miss_m") && v["release_miss_m"].is_number())
      out += "    release miss " + num(v, "release_miss_m", 1) + " m\n";
    if (auto td = v.find("touchdown"); td != v.end() && td->is_object())
      out += "    touchdown miss " + num(*td, "miss_m", 2) + " m, v_vert " + num(*td, "v_vertical_mps", 2) +
             " m/s, v_horiz " + num(*td, "v_horizontal_mps", 2) + " m/s\n";
    if (auto ev = v.find("events"); ev != v.end() && ev->is_array() && !ev->empty()) {
      out += "    events:";
      for (const auto& e : *ev) out += " " + str(e, "event") + "@" + num(e, "t_s", 0);
      out += "\n";
    }
  }
  return out;
}

std::string format_list(const json& reply) {
  std::string out = "tick " + str(reply, "tick") + "  t " + num(reply, "t", 1) + " s\n";
  if (auto vs = reply.find("vessels"); vs != reply.end() && vs->is_array()) {
    char buf[256];
    std::snprintf(buf, sizeof buf, "%-32s %-16s %-10s %s\n", "vessel", "class", "status", "owner");
    out += buf;
    for (const auto& v : *vs) {
      std::snprintf(buf, sizeof buf, "%-32s %-16s %-10s %s\n", str(v, "name").c_str(), str(v, "class").c_str(),
                    str(v, "status").c_str(), str(v, "owner").c_str());
      out += buf;
    }
  }
  if (auto bs = reply.find("bases"); bs != reply.end() && bs->is_array())
    for (const auto& b : *bs)
      out += "base " + str(b, "name") + " (lat " + num(b, "lat_deg", 3) + ", lon " + num(b, "lon_deg", 3) + ")\n";
  name_list(out, reply, "missions", "missions:");
  return out;
}

std::string format_help(const json& reply) {
  std::string out;
  if (auto keys = reply.find("keys"); keys != reply.end() && keys->is_array()) {
    out += str(reply, "vessel") + " (" + str(reply, "class") + ") keys:\n";
    for (const auto& k : *keys) {
      std::string name = str(k, "key");
      if (k.value("ctrl", false)) name = "ctrl+" + name;
      if (k.value("shift", false)) name = "shift+" + name;
      char buf[512];
      std::snprintf(buf, sizeof buf, "  %-12s %s\n", name.c_str(), str(k, "description").c_str());
      out += buf;
    }
  }
  name_list(out, reply, "messages", "server messages:");
  return out;
}

std::string format_message(const json& m) {
  const std::string type = str(m, "type");
  const std::string at = "[t=" + num(m, "t", 1) + "] ";
  if (type == "event") {
    std::string out = at + "event " + str(m, "vessel") + " " + str(m, "event");
    if (m.contains("owner")) out += " (owner " + str(m, "owner") + ")";
    if (m.contains("agl_m") && m["agl_m"].is_number()) out += " at " + num(m, "agl_m", 0) + " m above ground";
    return out + "\n";
  }
  if (type == "key_applied")
    return at + "key_applied " + str(m, "vessel") + " " + str(m, "key") + ": " +
           (m.value("accepted", false) ? "accepted" : "REFUSED") + " at tick " + str(m, "tick") +
           (m.contains("message") && !str(m, "message").empty() ? ": " + str(m, "message") : "") + "\n";
  if (type == "notice") return at + "notice: " + str(m, "message") + "\n";
  if (type == "disconnect") return "disconnect " + str(m, "reason") + ": " + str(m, "message") + "\n";
  if (type == "error") return "error " + str(m, "code") + ": " + str(m, "message") + "\n";
  if (type == "state") return format_state(m, false);
  return m.dump() + "\n";
}

}  // namespace drm1::client
