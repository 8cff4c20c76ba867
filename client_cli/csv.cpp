// CSV writing: cells from JSON values, header and rows from the `state` stream.
#include "client_cli/csv.hpp"

#include <algorithm>

#include "client_cli/telemetry.hpp"

namespace drm1::client {

const std::vector<std::string>& default_record_fields() {
  static const std::vector<std::string> fields = {
      "status",         "lon_deg",         "lat_deg",          "alt_m",
      "agl_m",          "v_vertical_mps",  "v_horizontal_mps", "mass_kg",
      "propellant_kg",  "peak_g",          "release_miss_m",   "touchdown.miss_m",
      "touchdown.v_vertical_mps", "touchdown.v_horizontal_mps"};
  return fields;
}

const std::vector<std::string>& record_message_columns() {
  static const std::vector<std::string> columns = {"tick", "t", "mjd", "warp"};
  return columns;
}

std::string csv_escape(std::string_view cell) {
  if (cell.find_first_of(",\"\r\n") == std::string_view::npos) return std::string(cell);
  std::string out = "\"";
  for (char c : cell) {
    if (c == '"') out += '"';
    out += c;
  }
  out += '"';
  return out;
}

std::string csv_cell(const nlohmann::json* value) {
  if (value == nullptr || value->is_null()) return {};
  if (value->is_string()) return value->get<std::string>();
  // nlohmann writes numbers in the shortest form that reads back to the same double.
  return value->dump();
}

std::vector<std::string> top_level_fields(const std::vector<std::string>& paths) {
  std::vector<std::string> out;
  for (const auto& p : paths) {
    std::string top = p.substr(0, p.find('.'));
    if (std::find(out.begin(), out.end(), top) == out.end()) out.push_back(std::move(top));
  }
  return out;
}

CsvWriter::CsvWriter(std::ostream& out, std::vector<std::string> vessel_fields)
    : out_(out), fields_(std::move(vessel_fields)) {}

void CsvWriter::header() {
  bool first = true;
  auto put = [&](const std::string& name) {
    if (!first) out_ << ',';
    first = false;
    out_ << csv_escape(name);
  };
  for (const auto& c : record_message_columns()) put(c);
  for (const auto& f : fields_) put(f);
  out_ << '\n';
}

bool CsvWriter::row(const nlohmann::json& state, std::string_view vessel) {
  const nlohmann::json* record = nullptr;
  if (auto vs = state.find("vessels"); vs != state.end() && vs->is_array())
    for (const auto& v : *vs)
      if (v.is_object() && v.contains("name") && v["name"] == vessel) record = &v;
  if (record == nullptr) return false;
  bool first = true;
  auto put = [&](const nlohmann::json* value) {
    if (!first) out_ << ',';
    first = false;
    out_ << csv_escape(csv_cell(value));
  };
  for (const auto& c : record_message_columns()) put(lookup_path(state, c));
  for (const auto& f : fields_) put(lookup_path(*record, f));
  out_ << '\n';
  ++rows_;
  return true;
}

}  // namespace drm1::client
