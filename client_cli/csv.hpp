// CSV output for `drm1-cli record`: RFC 4180 quoting, and one row per `state` message.
#pragma once

#include <ostream>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

namespace drm1::client {

/// The vessel fields `record` writes when none are asked for (scalars of the vessel record;
/// dotted paths reach into objects).
const std::vector<std::string>& default_record_fields();

/// Columns every row starts with, taken from the `state` message itself.
const std::vector<std::string>& record_message_columns();

/// A cell quoted when it holds a comma, a quote or a line break (quotes doubled).
std::string csv_escape(std::string_view cell);

/// A JSON value as a cell: numbers in their shortest exact form, strings as they are, booleans
/// as true/false, missing or null as empty, objects and arrays as compact JSON.
std::string csv_cell(const nlohmann::json* value);

/// The top-level vessel fields a subscription must ask for to fill these paths.
std::vector<std::string> top_level_fields(const std::vector<std::string>& paths);

class CsvWriter {
 public:
  CsvWriter(std::ostream& out, std::vector<std::string> vessel_fields);

  /// Writes the header line: the message columns, then the vessel fields.
  void header();

  /// Writes one row for `vessel` from a `state` message; false (nothing written) when the
  /// message does not carry that vessel.
  bool row(const nlohmann::json& state, std::string_view vessel);

  std::size_t rows() const { return rows_; }

 private:
  std::ostream& out_;
  std::vector<std::string> fields_;
  std::size_t rows_ = 0;
};

}  // namespace drm1::client
