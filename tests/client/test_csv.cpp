// The CSV writer behind `drm1-cli record`: quoting, cells from JSON, rows from state messages.
#include <gtest/gtest.h>

#include <sstream>

#include "client_cli/csv.hpp"

using namespace drm1::client;
using nlohmann::json;

TEST(Csv, QuotesOnlyWhatNeedsIt) {
  EXPECT_EQ(csv_escape("plain"), "plain");
  EXPECT_EQ(csv_escape("a,b"), "\"a,b\"");
  EXPECT_EQ(csv_escape("say \"hi\""), "\"say \"\"hi\"\"\"");
  EXPECT_EQ(csv_escape("two\nlines"), "\"two\nlines\"");
  EXPECT_EQ(csv_escape(""), "");
}

TEST(Csv, CellsFromJson) {
  const json n = 2.5900432, i = 42, s = "landed", b = true, nul = nullptr;
  EXPECT_EQ(csv_cell(&n), "2.5900432");
  EXPECT_EQ(csv_cell(&i), "42");
  EXPECT_EQ(csv_cell(&s), "landed");
  EXPECT_EQ(csv_cell(&b), "true");
  EXPECT_EQ(csv_cell(&nul), "");
  EXPECT_EQ(csv_cell(nullptr), "");
  const json obj = {{"miss_m", 0.5}};
  EXPECT_EQ(csv_cell(&obj), "{\"miss_m\":0.5}");
  // The shortest form that reads back exactly.
  const json third = 1.0 / 3.0;
  EXPECT_EQ(std::stod(csv_cell(&third)), 1.0 / 3.0);
}

TEST(Csv, TopLevelFieldsOfDottedPaths) {
  EXPECT_EQ(top_level_fields({"lat_deg", "touchdown.miss_m", "touchdown.v_vertical_mps", "alt_m"}),
            (std::vector<std::string>{"lat_deg", "touchdown", "alt_m"}));
}

TEST(Csv, HeaderAndRowsFromStateMessages) {
  std::ostringstream out;
  CsvWriter w(out, {"status", "lat_deg", "touchdown.miss_m"});
  w.header();
  const json s1 = {{"type", "state"}, {"tick", 100}, {"t", 2.0}, {"mjd", 54613.125}, {"warp", 1},
                   {"vessels", {{{"name", "other"}, {"status", "landed"}},
                                {{"name", "cargo_lander1"}, {"status", "orbiting"}, {"lat_deg", -10.5}}}}};
  const json s2 = {{"type", "state"}, {"tick", 200}, {"t", 4.0}, {"mjd", 54613.126}, {"warp", 100},
                   {"vessels", {{{"name", "cargo_lander1"}, {"status", "landed"}, {"lat_deg", 2.59},
                                 {"touchdown", {{"miss_m", 0.03}}}}}}};
  const json s3 = {{"type", "state"}, {"tick", 300}, {"t", 6.0}, {"vessels", json::array()}};
  EXPECT_TRUE(w.row(s1, "cargo_lander1"));
  EXPECT_TRUE(w.row(s2, "cargo_lander1"));
  EXPECT_FALSE(w.row(s3, "cargo_lander1"));
  EXPECT_EQ(w.rows(), 2u);
  EXPECT_EQ(out.str(),
            "tick,t,mjd,warp,status,lat_deg,touchdown.miss_m\n"
            "100,2.0,54613.125,1,orbiting,-10.5,\n"
            "200,4.0,54613.126,100,landed,2.59,0.03\n");
}

TEST(Csv, DefaultFieldsAreTheVesselRecordsNames) {
  const auto& f = default_record_fields();
  for (const char* name : {"status", "lon_deg", "lat_deg", "alt_m", "agl_m", "touchdown.miss_m", "release_miss_m"})
    EXPECT_NE(std::find(f.begin(), f.end(), name), f.end()) << name;
}
