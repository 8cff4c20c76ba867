// Tests of the scenario text layer: the manual's example, round trips, errors and value helpers.
#include "world/scenario/scenario_text.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>
#include <string>
#include <string_view>

namespace drm1::scenario {
namespace {

constexpr std::string_view kFile = "test.scn";

constexpr std::string_view kEnvironment =
    "BEGIN_ENVIRONMENT\n"
    "  System Sol\n"
    "  Date MJD 54613.125\n"
    "END_ENVIRONMENT\n";

// The BEGIN_SHIPS block of the DRM1 manual, section 6, as printed there.
constexpr std::string_view kManualShips = R"(BEGIN_SHIPS
cargo_lander1:DRM1_cargo
  STATUS Landed Mars
  POS -128.1892067 17.6125798
  HEADING 46.31
  AFCMODE 7
  PRPLEVEL 0:0.949199
  NAVFREQ 0 0
  CARGO 1 0 1 0
END
cargo_lander2:DRM1_cargo
  STATUS Landed Mars
  POS -128.1882067 17.6125798
  HEADING 46.31
  AFCMODE 7
  PRPLEVEL 0:0.949199
  NAVFREQ 0 0
  CARGO 1 0 1 0
END
cargo_lander3:DRM1_cargo
  STATUS Landed Mars
  POS -128.1872067 17.6125798
  HEADING 46.31
  AFCMODE 7
  PRPLEVEL 0:0.949199
  NAVFREQ 0 0
  CARGO 1 1 1 0
END
END_SHIPS
)";

std::string manual_scenario() {
  return std::string(kEnvironment) + std::string(kManualShips);
}

// Everything a scenario can carry: unknown sections (one with a nested block), two MFDs,
// unknown environment and vessel keys, comments, tabs, odd spacing and blank lines.
constexpr std::string_view kRich =
    "; saved by hand\n"
    "BEGIN_DESC\n"
    "DRM1 cargo landers at the base; the third has its rover out.\n"
    "\n"
    "\tSecond paragraph.\n"
    "END_DESC\n"
    "\n"
    "BEGIN_ENVIRONMENT ; where and when\n"
    "  System   Sol\n"
    "  Date MJD 54613.1234567891\n"
    "  Context DRM1\n"
    "  Script   drm1/intro   ; a lua script\n"
    "END_ENVIRONMENT\n"
    "BEGIN_FOCUS\n"
    "  Ship cargo_lander1\n"
    "END_FOCUS\n"
    "BEGIN_CAMERA\n"
    "  TARGET cargo_lander1\n"
    "  MODE Extern\n"
    "  POS 4.0 -10.5 12\n"
    "  BEGIN_PRESET\n"
    "  Track:cargo_lander1:40.00:RELATIVE 4.0 -10.5 12\n"
    "  END_PRESET\n"
    "END_CAMERA\n"
    "BEGIN_MFD Left\n"
    "  TYPE Surface\n"
    "END_MFD\n"
    "BEGIN_MFD Right\n"
    "  TYPE Map\n"
    "  REF Mars\n"
    "END_MFD\n"
    "BEGIN_XR_ADDON_STATE\n"
    "  anything ; with a comment kept verbatim\n"
    "\n"
    "END_XR_ADDON_STATE\n"
    "BEGIN_SHIPS\n"
    "cargo_lander1:DRM1_cargo\n"
    "\tSTATUS\tLanded Mars\n"
    "  POS -128.1892067    17.6125798\n"
    "  PRPLEVEL 0:0.949199 1:1\n"
    "  FUTURE_KEY  some   words here\n"
    "  FLIGHTDATA\n"
    "  CARGO 1 0 1 0 ; fuel, rover out, MAV, no shell\n"
    "END\n"
    "mav : DRM1_MAV\n"
    "  STATUS Orbiting Mars\n"
    "  RPOS 3500000 0 0\n"
    "END\n"
    "Phobos-base.2\n"
    "END\n"
    "END_SHIPS\n";

// Line numbers point into the text a document was read from; content is everything else.
ScenarioDoc without_line_numbers(ScenarioDoc doc) {
  for (Line& line : doc.environment_extra) line.line_no = 0;
  for (RawSection& section : doc.sections) section.line_no = 0;
  for (ShipBlock& ship : doc.ships) {
    ship.line_no = 0;
    for (Line& line : ship.lines) line.line_no = 0;
  }
  return doc;
}

void expect_round_trip(std::string_view text) {
  SCOPED_TRACE(std::string(text.substr(0, 200)));
  const ScenarioDoc first = parse_scenario(text, kFile);
  const std::string written = write_scenario(first);
  const ScenarioDoc second = parse_scenario(written, kFile);
  EXPECT_EQ(without_line_numbers(first), without_line_numbers(second)) << written;
  const std::string rewritten = write_scenario(second);
  EXPECT_EQ(rewritten, written);
  // Once in the writer's layout the text is a fixed point, line numbers included.
  EXPECT_EQ(parse_scenario(rewritten, kFile), second);
}

// Expects text to be refused at line with a message naming each of the fragments.
void expect_error(std::string_view text, int line, std::initializer_list<std::string_view> words) {
  SCOPED_TRACE(std::string(text));
  try {
    parse_scenario(text, "bad.scn");
    ADD_FAILURE() << "parsed without error";
  } catch (const ScenarioError& error) {
    EXPECT_EQ(error.line(), line) << error.what();
    EXPECT_EQ(error.file(), "bad.scn");
    EXPECT_EQ(std::string(error.what()),
              "bad.scn:" + std::to_string(line) + ": " + error.message());
    for (std::string_view word : words) {
      EXPECT_NE(error.message().find(word), std::string::npos)
          << "message '" << error.message() << "' lacks '" << word << "'";
    }
  }
}

Line line_of(std::string key, std::string value, int line_no = 7) {
  return Line{std::move(key), std::move(value), line_no};
}

// ---- the manual's example --------------------------------------------------------------------

TEST(ScenarioText, ManualSection6ShipsBlockParses) {
  const ScenarioDoc doc = parse_scenario(manual_scenario(), kFile);
  EXPECT_EQ(doc.system, "Sol");
  EXPECT_EQ(doc.mjd, 54613.125);
  EXPECT_TRUE(doc.environment_extra.empty());
  EXPECT_TRUE(doc.sections.empty());
  EXPECT_EQ(doc.section_order, (std::vector<std::string>{"ENVIRONMENT", "SHIPS"}));
  ASSERT_EQ(doc.ships.size(), 3u);

  const std::vector<Line> first = {
      {"STATUS", "Landed Mars", 7}, {"POS", "-128.1892067 17.6125798", 8}, {"HEADING", "46.31", 9},
      {"AFCMODE", "7", 10},         {"PRPLEVEL", "0:0.949199", 11},        {"NAVFREQ", "0 0", 12},
      {"CARGO", "1 0 1 0", 13},
  };
  EXPECT_EQ(doc.ships[0].name, "cargo_lander1");
  EXPECT_EQ(doc.ships[0].class_name, "DRM1_cargo");
  EXPECT_EQ(doc.ships[0].line_no, 6);
  EXPECT_EQ(doc.ships[0].lines, first);

  EXPECT_EQ(doc.ships[1].name, "cargo_lander2");
  EXPECT_EQ(doc.ships[1].line_no, 15);
  ASSERT_EQ(doc.ships[1].lines.size(), 7u);
  EXPECT_EQ(doc.ships[1].lines[1], (Line{"POS", "-128.1882067 17.6125798", 17}));

  EXPECT_EQ(doc.ships[2].name, "cargo_lander3");
  EXPECT_EQ(doc.ships[2].class_name, "DRM1_cargo");
  EXPECT_EQ(doc.ships[2].line_no, 24);
  ASSERT_EQ(doc.ships[2].lines.size(), 7u);
  EXPECT_EQ(doc.ships[2].lines[0], (Line{"STATUS", "Landed Mars", 25}));
  EXPECT_EQ(doc.ships[2].lines[6], (Line{"CARGO", "1 1 1 0", 31}));

  const Line* cargo = find_line(doc.ships[2], "cargo");
  ASSERT_NE(cargo, nullptr);
  EXPECT_EQ(parse_numbers(*cargo, 4, 4, kFile), (std::vector<double>{1, 1, 1, 0}));
  const Line* pos = find_line(doc.ships[0], "POS");
  ASSERT_NE(pos, nullptr);
  EXPECT_EQ(parse_numbers(*pos, 2, 2, kFile), (std::vector<double>{-128.1892067, 17.6125798}));
  const Line* prp = find_line(doc.ships[0], "PrpLevel");
  ASSERT_NE(prp, nullptr);
  EXPECT_EQ(parse_indexed_pairs(*prp, kFile), (std::vector<std::pair<int, double>>{{0, 0.949199}}));
}

TEST(ScenarioText, ManualExampleWritesBackAsItWasPrinted) {
  // The manual's text is already in Orbiter's layout, so the writer gives it back unchanged.
  const std::string written = write_scenario(parse_scenario(manual_scenario(), kFile));
  EXPECT_EQ(written, std::string(kEnvironment) + "\n" + std::string(kManualShips));
}

// ---- round trips -----------------------------------------------------------------------------

TEST(ScenarioText, RoundTripKeepsEveryField) {
  expect_round_trip(manual_scenario());
  expect_round_trip(kRich);
  expect_round_trip("");
  expect_round_trip("; nothing but a comment\n");
  expect_round_trip("BEGIN_SHIPS\nEND_SHIPS\n");
  expect_round_trip("BEGIN_DESC\nEND_DESC\n");
  expect_round_trip("BEGIN_DESC\n\n\nEND_DESC\nBEGIN_PANEL\nEND_PANEL\n");
  expect_round_trip("BEGIN_FOCUS\n  Ship x\nEND_FOCUS\n");
}

TEST(ScenarioText, UnknownKeysAndSectionsSurvive) {
  const ScenarioDoc doc = parse_scenario(kRich, kFile);
  EXPECT_EQ(doc.description,
            "DRM1 cargo landers at the base; the third has its rover out.\n\n\tSecond paragraph.");
  EXPECT_EQ(doc.system, "Sol");
  EXPECT_EQ(doc.mjd, 54613.1234567891);
  EXPECT_EQ(doc.environment_extra,
            (std::vector<Line>{{"Context", "DRM1", 11}, {"Script", "drm1/intro", 12}}));
  EXPECT_EQ(doc.section_order, (std::vector<std::string>{"DESC", "ENVIRONMENT", "FOCUS", "CAMERA",
                                                         "MFD", "MFD", "XR_ADDON_STATE", "SHIPS"}));
  ASSERT_EQ(doc.sections.size(), 5u);
  EXPECT_EQ(doc.sections[0].name, "FOCUS");
  EXPECT_EQ(doc.sections[0].line_no, 14);
  EXPECT_EQ(doc.sections[0].lines, (std::vector<std::string>{"  Ship cargo_lander1"}));
  EXPECT_EQ(doc.sections[1].name, "CAMERA");
  ASSERT_EQ(doc.sections[1].lines.size(), 6u);
  EXPECT_EQ(doc.sections[1].lines[3], "  BEGIN_PRESET");
  EXPECT_EQ(doc.sections[1].lines[5], "  END_PRESET");
  EXPECT_EQ(doc.sections[2].argument, "Left");
  EXPECT_EQ(doc.sections[3].argument, "Right");
  EXPECT_EQ(doc.sections[3].lines, (std::vector<std::string>{"  TYPE Map", "  REF Mars"}));
  EXPECT_EQ(doc.sections[4].lines,
            (std::vector<std::string>{"  anything ; with a comment kept verbatim", ""}));

  ASSERT_EQ(doc.ships.size(), 3u);
  const ShipBlock& lander = doc.ships[0];
  EXPECT_EQ(lander.lines, (std::vector<Line>{{"STATUS", "Landed Mars", 38},
                                             {"POS", "-128.1892067    17.6125798", 39},
                                             {"PRPLEVEL", "0:0.949199 1:1", 40},
                                             {"FUTURE_KEY", "some   words here", 41},
                                             {"FLIGHTDATA", "", 42},
                                             {"CARGO", "1 0 1 0", 43}}));
  EXPECT_EQ(doc.ships[1].name, "mav");
  EXPECT_EQ(doc.ships[1].class_name, "DRM1_MAV");
  EXPECT_EQ(doc.ships[2].name, "Phobos-base.2");
  EXPECT_EQ(doc.ships[2].class_name, "");
  EXPECT_TRUE(doc.ships[2].lines.empty());

  const std::string written = write_scenario(doc);
  for (std::string_view piece :
       {"BEGIN_MFD Left\n  TYPE Surface\nEND_MFD\n", "  FUTURE_KEY some   words here\n",
        "  BEGIN_PRESET\n  Track:cargo_lander1:40.00:RELATIVE 4.0 -10.5 12\n  END_PRESET\n",
        "BEGIN_XR_ADDON_STATE\n  anything ; with a comment kept verbatim\n\nEND_XR_ADDON_STATE\n",
        "mav:DRM1_MAV\n", "Phobos-base.2\nEND\n", "  Script drm1/intro\n",
        "  Date MJD 54613.1234567891\n"}) {
    EXPECT_NE(written.find(piece), std::string::npos) << piece << "\nnot in\n" << written;
  }
}

TEST(ScenarioText, CommentsBlankLinesTabsAndBom) {
  const std::string text =
      "\xEF\xBB\xBF; a comment before anything\n"
      "   \t \n"
      "BEGIN_ENVIRONMENT\n"
      "\t; an indented comment\n"
      "\tSystem\tSol\t; trailing comment\n"
      "\tDate\tMJD\t54613.125;no space before it\n"
      "END_ENVIRONMENT\n"
      ";\n"
      "BEGIN_SHIPS ; the list\n"
      "; a comment between vessels\n"
      "\tlander:DRM1_cargo ; header comment\n"
      "\t\tHEADING\t46.31\t\n"
      "\t\t;STATUS Orbiting Mars\n"
      "\tEND ; of lander\n"
      "END_SHIPS\n"
      "; trailing comment without a newline";
  const ScenarioDoc doc = parse_scenario(text, kFile);
  EXPECT_EQ(doc.system, "Sol");
  EXPECT_EQ(doc.mjd, 54613.125);
  ASSERT_EQ(doc.ships.size(), 1u);
  EXPECT_EQ(doc.ships[0].name, "lander");
  EXPECT_EQ(doc.ships[0].class_name, "DRM1_cargo");
  EXPECT_EQ(doc.ships[0].line_no, 11);
  EXPECT_EQ(doc.ships[0].lines, (std::vector<Line>{{"HEADING", "46.31", 12}}));
  expect_round_trip(text);
}

TEST(ScenarioText, CrlfGivesTheSameDocumentAsLf) {
  std::string crlf;
  for (char c : std::string(kRich)) {
    if (c == '\n') crlf += '\r';
    crlf += c;
  }
  const ScenarioDoc from_lf = parse_scenario(kRich, kFile);
  const ScenarioDoc from_crlf = parse_scenario(crlf, kFile);
  EXPECT_EQ(from_crlf, from_lf);
  EXPECT_EQ(write_scenario(from_crlf), write_scenario(from_lf));
  // The writer speaks LF only.
  EXPECT_EQ(write_scenario(from_crlf).find('\r'), std::string::npos);
}

TEST(ScenarioText, KeysMatchWhateverTheirCaseAndAreWrittenAsRead) {
  const ScenarioDoc doc = parse_scenario(
      "begin_environment\n  system Sol\n  DATE mjd 51600\nend_environment\n"
      "Begin_Ships\nx:y\n  Status Landed Mars\n  STATUS ignored second\nend\nEnd_Ships\n",
      kFile);
  EXPECT_EQ(doc.mjd, 51600.0);
  ASSERT_EQ(doc.ships.size(), 1u);
  const Line* status = find_line(doc.ships[0], "STATUS");
  ASSERT_NE(status, nullptr);
  EXPECT_EQ(status->key, "Status");
  EXPECT_EQ(status->value, "Landed Mars");
  EXPECT_EQ(find_line(doc.ships[0], "POS"), nullptr);
  EXPECT_NE(write_scenario(doc).find("  Status Landed Mars\n  STATUS ignored second\n"),
            std::string::npos);
  EXPECT_TRUE(key_equals("PrpLevel", "PRPLEVEL"));
  EXPECT_FALSE(key_equals("PRPLEVEL", "PRPLEVELS"));
}

TEST(ScenarioText, DateFormatsConvertToMjd) {
  const auto mjd_of = [](std::string_view date) {
    return parse_scenario("BEGIN_ENVIRONMENT\n  Date " + std::string(date) + "\nEND_ENVIRONMENT\n",
                          kFile)
        .mjd;
  };
  EXPECT_EQ(mjd_of("MJD 54613.125"), 54613.125);
  EXPECT_EQ(mjd_of("JD 2454613.625"), 54613.125);
  EXPECT_EQ(mjd_of("JE 2000.0"), 51544.5);
  EXPECT_NEAR(mjd_of("JE 2008.5"), 51544.5 + 8.5 * 365.25, 1e-9);
  EXPECT_EQ(mjd_of("mjd +51544.5"), 51544.5);
  EXPECT_EQ(parse_scenario("BEGIN_ENVIRONMENT\nEND_ENVIRONMENT\n", kFile).mjd, kDefaultMjd);
}

TEST(ScenarioText, DateSurvivesWritingExactly) {
  std::mt19937_64 random(20240601);
  std::uniform_real_distribution<double> days(40000.0, 80000.0);
  for (int i = 0; i < 1000; ++i) {
    ScenarioDoc doc;
    doc.mjd = days(random);
    const ScenarioDoc back = parse_scenario(write_scenario(doc), kFile);
    ASSERT_EQ(back.mjd, doc.mjd) << write_scenario(doc);
  }
}

TEST(ScenarioText, DocumentBuiltInCodeGetsOrbiterOrder) {
  ScenarioDoc doc;
  doc.description = "Built in code.";
  doc.system = "Sol";
  doc.mjd = 54613.125;
  doc.sections.push_back(RawSection{"FOCUS", "", 0, {"  Ship hab1"}});
  doc.ships.push_back(ShipBlock{"hab1", "DRM1_hab", 0, {{"STATUS", "Landed Mars", 0}}});
  EXPECT_EQ(write_scenario(doc),
            "BEGIN_DESC\nBuilt in code.\nEND_DESC\n\n"
            "BEGIN_ENVIRONMENT\n  System Sol\n  Date MJD 54613.125\nEND_ENVIRONMENT\n\n"
            "BEGIN_FOCUS\n  Ship hab1\nEND_FOCUS\n\n"
            "BEGIN_SHIPS\nhab1:DRM1_hab\n  STATUS Landed Mars\nEND\nEND_SHIPS\n");

  // Content added after reading lands where Orbiter keeps it, never lost.
  ScenarioDoc read = parse_scenario("BEGIN_SHIPS\nEND_SHIPS\n", kFile);
  read.sections.push_back(RawSection{"HUD", "", 0, {"  TYPE Surface"}});
  read.description = "Added.";
  read.mjd = 54000.0;
  EXPECT_EQ(write_scenario(read),
            "BEGIN_DESC\nAdded.\nEND_DESC\n\n"
            "BEGIN_ENVIRONMENT\n  System Sol\n  Date MJD 54000\nEND_ENVIRONMENT\n\n"
            "BEGIN_HUD\n  TYPE Surface\nEND_HUD\n\n"
            "BEGIN_SHIPS\nEND_SHIPS\n");
}

TEST(ScenarioText, WriteRefusesWhatNoScenarioCouldCarry) {
  const auto refuses = [](const ScenarioDoc& doc) {
    EXPECT_THROW(write_scenario(doc), std::invalid_argument);
  };
  const ScenarioDoc good = parse_scenario(manual_scenario(), kFile);
  ScenarioDoc doc = good;
  doc.ships[0].name = "cargo lander";
  refuses(doc);
  doc = good;
  doc.ships[1].name = "CARGO_LANDER1";
  refuses(doc);
  doc = good;
  doc.ships[0].lines[0].value = "Landed Mars; really";
  refuses(doc);
  doc = good;
  doc.ships[0].lines.push_back({"END", "", 0});
  refuses(doc);
  doc = good;
  doc.description = "fine\nEND_DESC\nnot fine";
  refuses(doc);
  doc = good;
  doc.sections.push_back(RawSection{"CAMERA", "", 0, {"  BEGIN_PRESET"}});
  refuses(doc);
  doc = good;
  doc.environment_extra.push_back({"Date", "MJD 1", 0});
  refuses(doc);
  doc = good;
  doc.mjd = std::nan("");
  refuses(doc);
  EXPECT_NO_THROW(write_scenario(good));
}

TEST(ScenarioText, MultiMegabyteFileParses) {
  std::string text(kEnvironment);
  text += "BEGIN_SHIPS\n";
  constexpr int kShips = 20000;
  for (int i = 0; i < kShips; ++i) {
    text += "lander" + std::to_string(i) + ":DRM1_cargo\n";
    text += "  STATUS Landed Mars\n  POS -128.1892067 17.6125798\n  HEADING 46.31\n";
    text += "  AFCMODE 7\n  PRPLEVEL 0:0.949199\n  NAVFREQ 0 0\n  CARGO 1 0 1 0\n";
    text += "  ; a comment line to make it longer than it needs to be\nEND\n";
  }
  text += "END_SHIPS\n";
  ASSERT_GT(text.size(), 3'000'000u);
  const ScenarioDoc doc = parse_scenario(text, kFile);
  ASSERT_EQ(doc.ships.size(), static_cast<std::size_t>(kShips));
  EXPECT_EQ(doc.ships.back().name, "lander19999");
  EXPECT_EQ(doc.ships.back().lines.back().line_no, 5 + 10 * (kShips - 1) + 8);
  EXPECT_EQ(parse_scenario(write_scenario(doc), kFile).ships.size(), doc.ships.size());
}

TEST(ScenarioText, DamagedInputFailsCleanlyOrRoundTrips) {
  // Seeded, so a failure is reproducible: each mutant is either refused with a ScenarioError at
  // a line inside the text, or read into a document that writes and reads back to itself.
  const std::string base(kRich);
  const std::string alphabet = " \t\r\n;:_.-+BEGINDaeEND_SHIPSx019";
  std::mt19937 random(1234);
  int parsed = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    std::string text = base;
    const int edits = 1 + static_cast<int>(random() % 4);
    for (int e = 0; e < edits; ++e) {
      const std::size_t at = random() % (text.size() + 1);
      const char c = alphabet[random() % alphabet.size()];
      switch (random() % 3) {
        case 0:
          text.insert(at, 1, c);
          break;
        case 1:
          if (at < text.size()) text.erase(at, 1);
          break;
        default:
          if (at < text.size()) text[at] = c;
          break;
      }
    }
    ScenarioDoc doc;
    try {
      doc = parse_scenario(text, kFile);
    } catch (const ScenarioError& error) {
      EXPECT_GE(error.line(), 1) << text;
      EXPECT_LE(error.line(), static_cast<int>(std::count(text.begin(), text.end(), '\n')) + 1);
      continue;
    }
    ++parsed;
    std::string written;
    ASSERT_NO_THROW(written = write_scenario(doc)) << text;
    const ScenarioDoc again = parse_scenario(written, kFile);
    ASSERT_EQ(without_line_numbers(again), without_line_numbers(doc)) << text;
    ASSERT_EQ(write_scenario(again), written) << text;
  }
  EXPECT_GT(parsed, 100);  // the mutants must not all be rejected, or the test proves little
}

// ---- structural errors -------------------------------------------------------------------------

TEST(ScenarioTextErrors, ShipHeaderWithoutName) {
  expect_error("BEGIN_SHIPS\n:DRM1_cargo\n  STATUS Landed Mars\nEND\nEND_SHIPS\n", 2,
               {"no vessel name", "<name>:<class>"});
  expect_error("BEGIN_SHIPS\n  : \nEND\nEND_SHIPS\n", 2, {"no vessel name"});
}

TEST(ScenarioTextErrors, ShipsWithoutEndShips) {
  expect_error(std::string(kEnvironment) + "BEGIN_SHIPS\nx:y\nEND\n", 5,
               {"BEGIN_SHIPS", "no END_SHIPS"});
  expect_error("BEGIN_SHIPS\nx:y\nEND\nBEGIN_FOCUS\n  Ship x\nEND_FOCUS\n", 4,
               {"BEGIN_SHIPS at line 1", "no END_SHIPS", "BEGIN_FOCUS"});
}

TEST(ScenarioTextErrors, ShipWithoutEnd) {
  expect_error("BEGIN_SHIPS\nlander:DRM1_cargo\n  STATUS Landed Mars\nEND_SHIPS\n", 4,
               {"'lander'", "line 2", "no END", "END_SHIPS"});
  expect_error("BEGIN_SHIPS\nlander:DRM1_cargo\n  STATUS Landed Mars\n", 2,
               {"'lander'", "no END", "end of the file"});
}

TEST(ScenarioTextErrors, SectionWithoutEnd) {
  expect_error("BEGIN_FOCUS\n  Ship x\n", 1, {"BEGIN_FOCUS", "no END_FOCUS"});
  expect_error("BEGIN_DESC\nSome words\n", 1, {"BEGIN_DESC", "no END_DESC"});
  expect_error("BEGIN_ENVIRONMENT\n  System Sol\n", 1, {"no END_ENVIRONMENT"});
  expect_error("BEGIN_CAMERA\n  BEGIN_PRESET\n  Cockpit:x:40\n", 2, {"BEGIN_PRESET", "END_PRESET"});
  expect_error("BEGIN_ENVIRONMENT\n  System Sol\nBEGIN_SHIPS\nEND_SHIPS\n", 3,
               {"BEGIN_ENVIRONMENT at line 1", "no END_ENVIRONMENT", "BEGIN_SHIPS"});
}

TEST(ScenarioTextErrors, EndThatDoesNotMatch) {
  expect_error("BEGIN_FOCUS\n  Ship x\nEND_CAMERA\n", 3,
               {"'END_CAMERA'", "BEGIN_FOCUS at line 1", "expected END_FOCUS"});
  expect_error("BEGIN_CAMERA\n  BEGIN_PRESET\n  Cockpit:x:40\nEND_CAMERA\n", 4,
               {"'END_CAMERA'", "BEGIN_PRESET at line 2", "expected END_PRESET"});
  expect_error("BEGIN_ENVIRONMENT\n  System Sol\nEND_ENVIRONMNT\n", 3,
               {"'END_ENVIRONMNT'", "expected END_ENVIRONMENT"});
  expect_error("BEGIN_SHIPS\nEND_SHIP\n", 2, {"'END_SHIP'", "expected END_SHIPS"});
  expect_error("BEGIN_DESC\nwords\nEND_FOCUS\n", 3, {"expected END_DESC"});
  expect_error("END_FOCUS\n", 1, {"outside any section", "BEGIN_FOCUS"});
  expect_error("BEGIN_SHIPS\nEND\nEND_SHIPS\n", 2, {"END without a vessel"});
  expect_error("BEGIN_FOCUS\nEND_FOCUS trailing\n", 2, {"END_FOCUS takes nothing after it"});
}

TEST(ScenarioTextErrors, DateThatIsNotANumber) {
  const auto env = [](std::string_view date) {
    return "BEGIN_ENVIRONMENT\n  System Sol\n  Date " + std::string(date) + "\nEND_ENVIRONMENT\n";
  };
  expect_error(env("MJD soon"), 3, {"Date", "expected a number after MJD", "'soon'"});
  expect_error(env("MJD 54613.125abc"), 3, {"expected a number", "'54613.125abc'"});
  expect_error(env("MJD"), 3, {"expected a number after MJD", "nothing"});
  expect_error(env("MJD 1 2"), 3, {"nothing else"});
  expect_error(env("MJD nan"), 3, {"finite"});
  expect_error(env("MJD inf"), 3, {"finite"});
  expect_error(env("54613.125"), 3, {"'MJD <days>'", "'JD <days>'", "'JE <years>'"});
  expect_error(env("JE 1e306"), 3, {"out of range"});
  expect_error("BEGIN_ENVIRONMENT\n  Date MJD 1\n  Date MJD 2\nEND_ENVIRONMENT\n", 3,
               {"twice", "line 2"});
  expect_error("BEGIN_ENVIRONMENT\n  System\nEND_ENVIRONMENT\n", 2, {"planetary system"});
}

TEST(ScenarioTextErrors, ContentOutsideAnySection) {
  expect_error("; fine\ncargo_lander1:DRM1_cargo\n", 2,
               {"'cargo_lander1:DRM1_cargo'", "outside any section", "BEGIN_<section>"});
  expect_error(std::string(kEnvironment) + "\nSTATUS Landed Mars\n", 6, {"outside any section"});
  expect_error(std::string(kEnvironment) + std::string(kManualShips) + "END\n", 34,
               {"outside any section"});
  expect_error("BEGIN_\nEND_\n", 1, {"section name"});
}

TEST(ScenarioTextErrors, DuplicateVesselNames) {
  std::string text = manual_scenario();
  text.replace(text.find("cargo_lander3"), 13, "cargo_lander1");
  expect_error(text, 24, {"duplicate vessel name 'cargo_lander1'", "line 6"});
  expect_error("BEGIN_SHIPS\nhab:a\nEND\nHAB:b\nEND\nEND_SHIPS\n", 4, {"duplicate", "line 2"});
}

TEST(ScenarioTextErrors, VesselNamesOrbiterWouldNotAccept) {
  expect_error("BEGIN_SHIPS\ncargo lander:DRM1_cargo\nEND\nEND_SHIPS\n", 2,
               {"'cargo lander'", "whitespace"});
  expect_error("BEGIN_SHIPS\nlander#1:DRM1_cargo\nEND\nEND_SHIPS\n", 2,
               {"'lander#1'", "letters, digits, '_', '-' and '.'"});
  expect_error("BEGIN_SHIPS\nl\xC3\xA4nder\nEND\nEND_SHIPS\n", 2, {"letters, digits"});
  expect_error("BEGIN_SHIPS\nlander:DRM1 cargo\nEND\nEND_SHIPS\n", 2,
               {"class name 'DRM1 cargo'", "whitespace"});
  // A forgotten header shows up as a "name" with spaces in it.
  expect_error("BEGIN_SHIPS\nx:y\nEND\n  STATUS Landed Mars\nEND\nEND_SHIPS\n", 4,
               {"'STATUS Landed Mars'", "<name>:<class>"});
  EXPECT_TRUE(is_valid_vessel_name("Phobos-base.2_a"));
  EXPECT_FALSE(is_valid_vessel_name(""));
}

TEST(ScenarioTextErrors, SecondCopyOfASingleSection) {
  expect_error("BEGIN_SHIPS\nEND_SHIPS\nBEGIN_SHIPS\nEND_SHIPS\n", 3, {"second BEGIN_SHIPS", "1"});
  expect_error(std::string(kEnvironment) + std::string(kEnvironment), 5,
               {"second BEGIN_ENVIRONMENT"});
  expect_error("BEGIN_SHIPS x\nEND_SHIPS\n", 1, {"takes nothing after it"});
}

TEST(ScenarioTextErrors, MessageCarriesTheFileName) {
  try {
    parse_scenario("BEGIN_FOCUS\n", "scenarios/04 Examples.scn");
    FAIL() << "parsed without error";
  } catch (const ScenarioError& error) {
    EXPECT_STREQ(error.what(),
                 "scenarios/04 Examples.scn:1: BEGIN_FOCUS has no END_FOCUS before "
                 "the end of the file");
  }
}

// ---- value helpers -----------------------------------------------------------------------------

TEST(ScenarioTextValues, ParseNumbersAcceptsWellFormedLists) {
  EXPECT_EQ(parse_numbers(line_of("POS", "-128.1892067 17.6125798"), 2, 2, kFile),
            (std::vector<double>{-128.1892067, 17.6125798}));
  EXPECT_EQ(parse_numbers(line_of("RPOS", "3.5e6\t-1E3   +2"), 3, 3, kFile),
            (std::vector<double>{3.5e6, -1e3, 2.0}));
  EXPECT_EQ(parse_numbers(line_of("ALT", "0.5"), 0, 1, kFile), (std::vector<double>{0.5}));
  EXPECT_EQ(parse_numbers(line_of("ALT", ".5"), 1, 1, kFile), (std::vector<double>{0.5}));
  EXPECT_TRUE(parse_numbers(line_of("NAVFREQ", ""), 0, kNoLimit, kFile).empty());
  EXPECT_EQ(parse_numbers(line_of("NAVFREQ", "0 0 1 2 3"), 1, kNoLimit, kFile).size(), 5u);
}

void expect_value_error(const std::function<void()>& call, int line,
                        std::initializer_list<std::string_view> words) {
  try {
    call();
    ADD_FAILURE() << "accepted";
  } catch (const ScenarioError& error) {
    EXPECT_EQ(error.line(), line);
    EXPECT_EQ(error.file(), kFile);
    for (std::string_view word : words) {
      EXPECT_NE(error.message().find(word), std::string::npos)
          << "message '" << error.message() << "' lacks '" << word << "'";
    }
  }
}

TEST(ScenarioTextValues, ParseNumbersRefusesBadLists) {
  const auto numbers = [](const std::string& key, const std::string& value, std::size_t lo,
                          std::size_t hi) {
    return [=] { parse_numbers(line_of(key, value, 12), lo, hi, kFile); };
  };
  expect_value_error(numbers("HEADING", "1.0abc", 1, 1), 12,
                     {"HEADING", "expected a number", "'1.0abc'"});
  expect_value_error(numbers("POS", "1 nan", 2, 2), 12, {"POS", "finite", "'nan'"});
  expect_value_error(numbers("POS", "inf 1", 2, 2), 12, {"finite", "'inf'"});
  expect_value_error(numbers("POS", "1e999 1", 2, 2), 12, {"finite"});
  expect_value_error(numbers("POS", "-128.1", 2, 2), 12, {"POS", "expected 2 numbers", "got 1"});
  expect_value_error(numbers("RPOS", "1 2 3 4", 3, 3), 12, {"expected 3 numbers", "got 4"});
  expect_value_error(numbers("ALT", "", 1, 1), 12, {"expected 1 number,", "got 0"});
  expect_value_error(numbers("X", "1", 2, 4), 12, {"expected 2 to 4 numbers"});
  expect_value_error(numbers("X", "", 1, kNoLimit), 12, {"expected at least 1 number"});
  expect_value_error(numbers("X", "1,2", 1, 2), 12, {"'1,2'"});
  expect_value_error(numbers("X", "++1", 1, 1), 12, {"expected a number"});
  expect_value_error(numbers("X", "0x10", 1, 1), 12, {"expected a number"});
}

TEST(ScenarioTextValues, ParseIndexedPairsAcceptsWellFormedLists) {
  using Pairs = std::vector<std::pair<int, double>>;
  EXPECT_EQ(parse_indexed_pairs(line_of("PRPLEVEL", "0:0.949199 1:1"), kFile),
            (Pairs{{0, 0.949199}, {1, 1.0}}));
  EXPECT_EQ(parse_indexed_pairs(line_of("THLEVEL", "3:0.5\t12:1e-3"), kFile),
            (Pairs{{3, 0.5}, {12, 1e-3}}));
  EXPECT_TRUE(parse_indexed_pairs(line_of("THLEVEL", ""), kFile).empty());
}

TEST(ScenarioTextValues, ParseIndexedPairsRefusesBadLists) {
  const auto pairs = [](const std::string& key, const std::string& value) {
    return [=] { parse_indexed_pairs(line_of(key, value, 9), kFile); };
  };
  expect_value_error(pairs("PRPLEVEL", "abc"), 9,
                     {"PRPLEVEL: expected <tank>:<level> pairs, got 'abc'"});
  expect_value_error(pairs("THLEVEL", "0:0.5 1"), 9, {"<thruster>:<level>", "'1'"});
  expect_value_error(pairs("PRPLEVEL", "0:0.9x"), 9, {"'0:0.9x'"});
  expect_value_error(pairs("PRPLEVEL", "-1:0.5"), 9, {"integer >= 0"});
  expect_value_error(pairs("PRPLEVEL", "1.5:0.5"), 9, {"integer >= 0"});
  expect_value_error(pairs("PRPLEVEL", ":0.5"), 9, {"integer >= 0"});
  expect_value_error(pairs("PRPLEVEL", "0:"), 9, {"'0:'"});
  expect_value_error(pairs("PRPLEVEL", "0:nan"), 9, {"finite"});
  expect_value_error(pairs("PRPLEVEL", "99999999999:1"), 9, {"integer >= 0"});
  expect_value_error(pairs("PRPLEVEL", "0:1 1:1 0:0.5"), 9, {"tank 0 given twice"});
  expect_value_error(pairs("IDS", "x"), 9, {"<id>:<level>"});
}

}  // namespace
}  // namespace drm1::scenario
