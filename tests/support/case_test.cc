// Case files: defaults, invalid files and overrides (matching the message), cross-checks,
// and that resolved_toml() loads back to the same effective values.
#include "support/case.h"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

#include "support/case_schema.h"

namespace mushy {
namespace {

bool contains(const std::string& s, const std::string& fragment) {
  return s.find(fragment) != std::string::npos;
}

// The CaseError of loading `text`, or a failure when it loads.
CaseError error_of(const std::string& text, const std::vector<std::string>& overrides = {}) {
  try {
    Case::from_string(text, "test.toml", overrides);
  } catch (const CaseError& e) {
    return e;
  }
  ADD_FAILURE() << "case loaded:\n" << text;
  return CaseError("none", {});
}

#define EXPECT_CONTAINS(haystack, needle)                                                 \
  EXPECT_TRUE(contains((haystack), (needle))) << "message:\n"                             \
                                              << (haystack) << "\nexpected to contain:\n" \
                                              << (needle)

// ------------------------------------------------------------------ defaults

TEST(CaseDefaults, EmptyFileGivesTheDocumentedDefaultsInSi) {
  const Case c = Case::from_string("", "cases/example-run.toml");
  EXPECT_EQ(c.string("run.name"), "example-run");  // the file's stem
  EXPECT_EQ(c.integer("run.seed"), 1);
  EXPECT_EQ(c.string("run.mode"), "one-way");
  EXPECT_EQ(c.string("run.output_dir"), "results");
  EXPECT_EQ(c.string("geometry.dimension"), "plane-strain");
  EXPECT_DOUBLE_EQ(c.quantity("geometry.magnet_width"), 0.01);
  EXPECT_DOUBLE_EQ(c.quantity("geometry.thickness"), 1e-3);
  EXPECT_DOUBLE_EQ(c.quantity("stroke.final_reduction"), 0.5);
  EXPECT_DOUBLE_EQ(c.quantity("stroke.die_speed"), 1e-3);
  EXPECT_EQ(c.integer("stroke.increments"), 50);
  EXPECT_EQ(c.string("grains.shape"), "ellipse");
  EXPECT_EQ(c.integer("grains.count"), 500);
  EXPECT_DOUBLE_EQ(c.quantity("grains.solid_fraction"), 0.8);
  EXPECT_DOUBLE_EQ(c.number("grains.aspect_ratio"), 2.0);
  // Thesis values (models.md section 8).
  EXPECT_NEAR(c.quantity("grains.density"), 7860.0, 7860.0 * 1e-12);
  EXPECT_NEAR(c.quantity("contact.normal_stiffness"), 6.5e10, 6.5e10 * 1e-12);
  EXPECT_NEAR(c.quantity("contact.tangential_stiffness"), 1.5e10, 1.5e10 * 1e-12);
  EXPECT_DOUBLE_EQ(c.number("contact.friction"), 0.1);
  EXPECT_NEAR(c.quantity("liquid.density"), 6900.0, 6900.0 * 1e-12);
  EXPECT_NEAR(c.quantity("liquid.viscosity"), 8e-3, 8e-3 * 1e-12);
  EXPECT_EQ(c.string("liquid.model"), "drag");
  EXPECT_DOUBLE_EQ(c.number("contact.tolerance"), 1e-10);
  EXPECT_DOUBLE_EQ(c.number("time.mass_scaling"), 1e8);
  EXPECT_FALSE(c.has("time.time_step"));
  EXPECT_FALSE(c.has("fem.executable"));
  EXPECT_FALSE(c.has("dem.endpoint"));
  EXPECT_TRUE(c.has("grains.count"));
  EXPECT_EQ(c.integer_list("metrics.grid"), (std::vector<std::int64_t>{4, 4}));
  EXPECT_TRUE(c.quantity_list("output.frames_at").empty());  // every 2 %: make_run_settings
  EXPECT_TRUE(c.boolean("output.plots"));
  EXPECT_DOUBLE_EQ(c.quantity("transport.heartbeat"), 0.5);
  EXPECT_EQ(c.integer("transport.max_message_size"), 256);
  for (const auto& spec : case_schema()) {
    EXPECT_EQ(c.origin(spec.full_name()), Case::Origin::kDefault) << spec.full_name();
  }
}

TEST(CaseSchema, EveryKeyIsReadableByItsAccessor) {
  const Case c = Case::from_string("", "x.toml");
  for (const auto& spec : case_schema()) {
    const std::string k = spec.full_name();
    if (!c.has(k)) continue;
    switch (spec.kind) {
      case KeyKind::kQuantity:
      case KeyKind::kPercent:
        EXPECT_TRUE(std::isfinite(c.quantity(k))) << k;
        break;
      case KeyKind::kNumber:
        EXPECT_TRUE(spec.range.contains(c.number(k))) << k;
        break;
      case KeyKind::kInteger:
        EXPECT_TRUE(spec.range.contains(static_cast<double>(c.integer(k)))) << k;
        break;
      case KeyKind::kEnum:
        EXPECT_NE(std::find(spec.allowed.begin(), spec.allowed.end(), c.string(k)),
                  spec.allowed.end())
            << k;
        break;
      case KeyKind::kString:
        EXPECT_FALSE(c.string(k).empty()) << k;
        break;
      case KeyKind::kBool:
        (void)c.boolean(k);
        break;
      case KeyKind::kPercentList:  // output.frames_at: empty by default (every 2 %)
        EXPECT_EQ(c.quantity_list(k).empty(), k == "output.frames_at") << k;
        break;
      case KeyKind::kIntegerList:
        EXPECT_EQ(c.integer_list(k).size(), spec.list_length) << k;
        break;
    }
    EXPECT_FALSE(spec.help.empty()) << k;
  }
}

TEST(CaseSchema, NamesAreUniqueAndHelpListsEveryKey) {
  const std::string help = schema_help();
  std::vector<std::string> names;
  for (const auto& spec : case_schema()) {
    EXPECT_EQ(std::count(names.begin(), names.end(), spec.full_name()), 0) << spec.full_name();
    names.push_back(spec.full_name());
    EXPECT_CONTAINS(help, spec.full_name());
  }
  EXPECT_CONTAINS(help, "\"65 MN/mm\"");
  EXPECT_CONTAINS(help, "allowed: in (0 %, 95 %]");
  EXPECT_CONTAINS(help, "one of common-normal, perram-wertheim");
  EXPECT_GE(names.size(), 59u);  // the keys of the brief; more may come
}

TEST(CaseSchema, RangesAreOpenOrClosedAsDeclared) {
  const KeySpec* psi = find_key_spec("grains.solid_fraction");
  ASSERT_NE(psi, nullptr);
  EXPECT_FALSE(psi->range.contains(0.0));
  EXPECT_TRUE(psi->range.contains(0.95));
  EXPECT_FALSE(psi->range.contains(0.9500001));
  const KeySpec* kt = find_key_spec("contact.tangential_stiffness");
  EXPECT_TRUE(kt->range.contains(0.0));
  EXPECT_FALSE(kt->range.contains(-1.0));
  EXPECT_EQ(find_key_spec("grains.nope"), nullptr);
  EXPECT_EQ(find_key_spec("grains"), nullptr);
}

// Issue 17: a quantity whose declared range is open at an end is bounded there by what a
// forming case can have, so 1e-300 and 1e300 are refused at load, naming the key.
TEST(CaseSchema, EveryLengthSpeedDensityViscosityIsBoundedBothWays) {
  int bounded = 0;
  for (const KeySpec& k : case_schema()) {
    if (k.kind != KeyKind::kQuantity) continue;
    for (const Dimension d : {dims::kLength, dims::kSpeed, dims::kDensity, dims::kViscosity,
                              dims::kStiffness, dims::kPressure, dims::kTime}) {
      if (k.dim != d) continue;
      ++bounded;
      EXPECT_TRUE(k.range.lo && k.range.hi) << k.full_name();
      EXPECT_FALSE(k.range.contains(1e300)) << k.full_name();
      // Zero, where the range takes it, stays allowed (no tangential stiffness, no modulus).
      if (!k.range.contains(0.0)) {
        EXPECT_FALSE(k.range.contains(1e-300)) << k.full_name();
      }
      EXPECT_FALSE(k.range.contains(-1e300)) << k.full_name();
      EXPECT_FALSE(k.range.contains(std::numeric_limits<double>::infinity())) << k.full_name();
      EXPECT_CONTAINS(k.help, "Bounded to what a forming case can have") << k.full_name();
    }
  }
  EXPECT_GE(bounded, 20);
}

TEST(CaseErrors, QuantityOverflowingToInfNamesTheKeyTheTextAndTheRange) {
  try {
    Case::from_string("[grains]\ndensity = \"1e308 kg/mm^3\"\n", "t.toml");
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_CONTAINS(e.what(),
                    "grains.density = '1e308 kg/mm^3': is inf in SI units, not a "
                    "finite number; expected a density in [1e-08 g/mm^3, 1 g/mm^3]");
  }
}

// ------------------------------------------------------------------ invalid files

struct BadFile {
  const char* file;
  std::vector<std::string> fragments;
};

class BadCaseFile : public ::testing::TestWithParam<BadFile> {};

TEST_P(BadCaseFile, MessageNamesKeyValueAndWhatIsAllowed) {
  const BadFile& b = GetParam();
  const std::filesystem::path path = std::filesystem::path(MUSHY_BAD_CASES) / b.file;
  ASSERT_TRUE(std::filesystem::exists(path)) << path;
  try {
    Case::load(path);
    FAIL() << path << " loaded";
  } catch (const CaseError& e) {
    const std::string what = e.what();
    EXPECT_CONTAINS(what, path.string());  // the file name
    for (const auto& f : b.fragments) EXPECT_CONTAINS(what, f);
  }
}

INSTANTIATE_TEST_SUITE_P(
    Files, BadCaseFile,
    ::testing::Values(
        BadFile{"unknown_key.toml",
                {"unknown_key.toml:3: unknown key 'grains.cout'; did you mean 'grains.count'?"}},
        BadFile{"bad_unit.toml",
                {"contact.normal_stiffness = '65 MNmm': unknown unit 'MNmm' in '65 MNmm'; known "
                 "units:",
                 "expected a stiffness (force/length) such as '65 MN/mm'"}},
        BadFile{"solid_fraction_120.toml",
                {"grains.solid_fraction = 120 %: must be in (0 %, 95 %]"}},
        BadFile{"solid_fraction_95_1.toml",
                {"grains.solid_fraction = 95.1 %: must be in (0 %, 95 %]"}},
        BadFile{"run_name_300_characters.toml",
                {"run.name = '" + std::string(300, 'r') +
                 "': has 300 characters; at most 255 (it names the results folder)"}},
        BadFile{"output_dir_proc.toml",
                {"run.output_dir = '/proc': '/proc' is on a kernel file system (/proc, /sys): no "
                 "folder can be made; give a folder that exists or can be made, and is writable"}},
        BadFile{"output_dir_not_a_folder.toml",
                {"run.output_dir = '/dev/null': exists and is not a folder; give a folder"}},
        BadFile{"negative_stiffness.toml",
                {"contact.normal_stiffness = -65 MN/mm: must be in [1e-15 MN/mm, 10000000 MN/mm]"}},
        BadFile{"bad_enum.toml",
                {"contact.method = 'perram_wertheim': must be one of common-normal, "
                 "perram-wertheim; did you mean 'perram-wertheim'?"}},
        BadFile{"missing_unit.toml",
                {"grains.density = 7860: missing unit; write a density as a string with its "
                 "unit, such as '0.00786 g/mm^3'"}},
        BadFile{"wrong_type.toml",
                {"grains.count = '500': wrong type (a string); expected an integer such as 500 "
                 "(write it without quotes)"}},
        BadFile{"wrong_dimension.toml",
                {"grains.density = '65 MN/mm': unit has the dimension of force/length; expected "
                 "a density such as '0.00786 g/mm^3'"}},
        BadFile{"unknown_section.toml", {"unknown section [grain]; did you mean [grains]?"}},
        BadFile{"disc_aspect.toml",
                {"grains.shape = 'disc' requires grains.aspect_ratio = 1; got "
                 "grains.aspect_ratio = 2.0 (default); set grains.aspect_ratio = 1"}},
        BadFile{"bad_syntax.toml", {"bad_syntax.toml:3:", "not valid TOML"}},
        // Issue 17: values the services once took over the contract, refused in the case.
        BadFile{"aspect_ratio_inf.toml",
                {"aspect_ratio_inf.toml:3: grains.aspect_ratio = inf: must be a finite number in "
                 "[1, 20]"}},
        BadFile{"friction_inf.toml",
                {"friction_inf.toml:3: contact.friction = inf: must be a finite number in [0, "
                 "10]"}},
        BadFile{"tolerance_nan.toml",
                {"tolerance_nan.toml:3: contact.tolerance = nan: must be a finite number in (0, "
                 "0.01]"}},
        BadFile{"nodes_per_side_2_31.toml",
                {"nodes_per_side_2_31.toml:3: fem.nodes_per_side = 2147483648: must be in [2, "
                 "10000]"}},
        BadFile{"growth_stages_2_32.toml",
                {"growth_stages_2_32.toml:3: packing.growth_stages = 4294967295: must be in [1, "
                 "1000]"}},
        BadFile{"mass_scaling_inf.toml",
                {"mass_scaling_inf.toml:3: time.mass_scaling = inf: must be a finite number in "
                 "[1, 1e+20]"}},
        // Issue 17: values that passed validate and failed later without naming the key.
        BadFile{"stiffness_overflow.toml",
                {"contact.normal_stiffness = '1e300 MN/mm': is inf in SI units, not a finite "
                 "number; expected a stiffness (force/length) in [1e-15 MN/mm, 10000000 MN/mm]"}},
        BadFile{"pressure_overflow.toml",
                {"fem.flow_stress_constant = '1e308 GPa': is inf in SI units, not a finite "
                 "number; expected a pressure in [1e-12 MPa, 1e+12 MPa]"}},
        BadFile{"die_speed_1e-300.toml",
                {"stroke.die_speed = 1e-300 mm/s: must be in [1e-06 mm/s, 1000000 mm/s]"}},
        BadFile{"width_1e300.toml",
                {"fem.capsule_width = 1e+300 mm: must be in [1e-06 mm, 100000 mm]"}},
        BadFile{"density_1e-300.toml",
                {"grains.density = 1e-300 g/mm^3: must be in [1e-08 g/mm^3, 1 g/mm^3]"}},
        BadFile{"viscosity_1e300.toml",
                {"liquid.viscosity = 1e+300 mPa*s: must be in [1e-06 mPa*s, 1e+19 mPa*s]"}},
        BadFile{"thickness_1e-300.toml",
                {"geometry.thickness = 1e-300 mm: must be in [1e-06 mm, 100000 mm]"}},
        BadFile{"many_errors.toml",
                {"case '", "5 errors", "many_errors.toml:3: run.seed = -1: must be >= 0",
                 "many_errors.toml:6: grains.solid_fraction = '80': missing unit",
                 "many_errors.toml:7: grains.aspect_ratio = '2': wrong type (a string); "
                 "expected a number such as 2 (write it without quotes)",
                 "many_errors.toml:11: unknown key 'contact.frction'; did you mean "
                 "'contact.friction'?",
                 "many_errors.toml:14: output.frames_at[1] = '25 mm': unit has the dimension "
                 "of length; expected a percentage"}}));

TEST(CaseErrors, AllErrorsOfAFileAreCollectedOnePerLine) {
  try {
    Case::load(std::filesystem::path(MUSHY_BAD_CASES) / "many_errors.toml");
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_EQ(e.errors().size(), 5u);
    const std::string what = e.what();
    EXPECT_EQ(std::count(what.begin(), what.end(), '\n'), 5);  // header + one line per error
    for (const auto& line : e.errors()) EXPECT_CONTAINS(line, "many_errors.toml:");
    // In the order of the file, whatever order the TOML table keeps its keys in.
    const std::vector<std::string> lines{":3:", ":6:", ":7:", ":11:", ":14:"};
    for (std::size_t i = 0; i < lines.size(); ++i) EXPECT_CONTAINS(e.errors()[i], lines[i]);
  }
}

TEST(CaseErrors, EveryShippedBadCaseFails) {
  // cases/bad/ holds only invalid files; each must be refused (none may rot into a valid one).
  int n = 0;
  for (const auto& f : std::filesystem::directory_iterator(MUSHY_BAD_CASES)) {
    if (f.path().extension() != ".toml") continue;
    ++n;
    EXPECT_THROW(Case::load(f.path()), CaseError) << f.path();
  }
  EXPECT_GE(n, 10);
}

TEST(CaseErrors, MissingFile) {
  try {
    Case::load("/nonexistent/case.toml");
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_CONTAINS(std::string(e.what()), "cannot open case file '/nonexistent/case.toml'");
  }
}

TEST(CaseErrors, KeyOutsideAnySectionOrInTheWrongSection) {
  EXPECT_CONTAINS(std::string(error_of("seed = 3\n").what()),
                  "test.toml:1: key 'seed' is outside any section; did you mean 'run.seed'");
  EXPECT_CONTAINS(std::string(error_of("[grains]\nfriction = 0.2\n").what()),
                  "unknown key 'grains.friction'; did you mean '");
  // The suggestion is a key of the same name in another section (contact. or fem.friction).
  EXPECT_CONTAINS(std::string(error_of("[grains]\nfriction = 0.2\n").what()), ".friction'?");
  EXPECT_CONTAINS(std::string(error_of("grains = 3\n").what()),
                  "'grains' is a section: write it as [grains]");
  EXPECT_CONTAINS(std::string(error_of("[grains]\nzzzzzz = 1\n").what()),
                  "keys of [grains]: shape, count");
}

TEST(CaseErrors, TypesAndRanges) {
  EXPECT_CONTAINS(std::string(error_of("[grains]\ncount = 2.5\n").what()),
                  "grains.count = 2.5: wrong type (a float); expected an integer such as 500");
  EXPECT_CONTAINS(std::string(error_of("[grains]\ncount = 0\n").what()),
                  "grains.count = 0: must be in [1, 10000000]");
  EXPECT_CONTAINS(std::string(error_of("[output]\nplots = \"yes\"\n").what()),
                  "output.plots = 'yes': wrong type (a string); expected true or false");
  EXPECT_CONTAINS(std::string(error_of("[contact]\nfriction = -0.1\n").what()),
                  "contact.friction = -0.1: must be in [0, 10]");
  EXPECT_CONTAINS(std::string(error_of("[contact]\ntolerance = 0.0\n").what()),
                  "contact.tolerance = 0: must be in (0, 0.01]");
  EXPECT_CONTAINS(std::string(error_of("[contact]\nfriction = nan\n").what()),
                  "must be a finite number");
  EXPECT_CONTAINS(std::string(error_of("[stroke]\nfinal_reduction = \"0.5\"\n").what()),
                  "stroke.final_reduction = '0.5': missing unit; expected a percentage such as "
                  "'50 %'");
  EXPECT_CONTAINS(std::string(error_of("[stroke]\ndie_speed = \"1 mm\"\n").what()),
                  "unit has the dimension of length; expected a speed such as '1 mm/s'");
  EXPECT_CONTAINS(std::string(error_of("[metrics]\ngrid = [4]\n").what()),
                  "metrics.grid = [4]: must have 2 elements, such as [4, 4]");
  EXPECT_CONTAINS(std::string(error_of("[metrics]\ngrid = [4, 0]\n").what()),
                  "metrics.grid[1] = 0: must be in [1, 1000]");
  EXPECT_CONTAINS(std::string(error_of("[output]\nframes_at = \"25 %\"\n").what()),
                  "wrong type (a string); expected a list of percentages");
  EXPECT_CONTAINS(std::string(error_of("[run]\nname = \"a/b\"\n").what()),
                  "run.name = 'a/b': contains '/'");
  EXPECT_CONTAINS(std::string(error_of("[fem]\nendpoint = \"localhost:5\"\n").what()),
                  "fem.endpoint = 'localhost:5': must be a ZeroMQ endpoint");
}

// Issue 17: what could not hold the run's folder is refused by validate, naming the key; the
// run itself aborted on it (an uncaught filesystem_error) before.
TEST(CaseErrors, OutputFolderThatCannotBeMadeIsRefused) {
  const auto dir = std::filesystem::temp_directory_path() / "mushy_case_test_output_dir";
  std::filesystem::create_directories(dir);
  const std::string file = (dir / "a-file").string();
  std::FILE* f = std::fopen(file.c_str(), "w");
  ASSERT_NE(f, nullptr);
  std::fclose(f);
  auto refused = [](const std::string& value) {
    return std::string(error_of("[run]\noutput_dir = \"" + value + "\"\n").what());
  };
  EXPECT_CONTAINS(refused(file), "run.output_dir = '" + file + "': exists and is not a folder");
  EXPECT_CONTAINS(refused(file + "/below"), "'" + file + "' is not a folder");
  EXPECT_CONTAINS(refused("/proc/x/y"), "'/proc' is on a kernel file system");
  EXPECT_CONTAINS(refused("a/" + std::string(256, 'd')),
                  "run.output_dir = 'a/" + std::string(256, 'd') +
                      "': has a folder name of 256 characters; at most 255 each");
  // A folder to be made under a writable one, or the writable one itself, is fine.
  EXPECT_EQ(Case::from_string("[run]\noutput_dir = \"" + (dir / "new" / "deeper").string() + "\"\n",
                              "ok.toml")
                .string("run.output_dir"),
            (dir / "new" / "deeper").string());
  EXPECT_CONTAINS(std::string(error_of("[run]\nname = \"" + std::string(256, 'n') + "\"\n").what()),
                  "has 256 characters; at most 255");
  EXPECT_EQ(Case::from_string("[run]\nname = \"" + std::string(255, 'n') + "\"\n", "ok.toml")
                .string("run.name"),
            std::string(255, 'n'));
  // A non-ASCII character is named as such, not as a broken byte of it.
  EXPECT_CONTAINS(std::string(error_of("[run]\nname = \"caf\u00e9\"\n").what()),
                  "contains a non-ASCII character;");
}

TEST(CaseErrors, BadFileStemAsDefaultName) {
  try {
    Case::from_string("", "my case.toml");
    FAIL();
  } catch (const CaseError& e) {
    EXPECT_CONTAINS(std::string(e.what()), "run.name defaults to the file's stem 'my case'");
  }
  // Setting the name fixes it.
  EXPECT_EQ(Case::from_string("[run]\nname = \"ok\"\n", "my case.toml").string("run.name"), "ok");
}

// ------------------------------------------------------------------ cross-checks

TEST(CaseCrossChecks, DiscNeedsAspectRatioOne) {
  const Case c = Case::from_string("[grains]\nshape = \"disc\"\naspect_ratio = 1\n", "d.toml");
  EXPECT_EQ(c.string("grains.shape"), "disc");
}

TEST(CaseCrossChecks, FramesWithinTheStrokeAndAscending) {
  EXPECT_CONTAINS(std::string(error_of("[stroke]\nfinal_reduction = \"35 %\"\n[output]\n"
                                       "frames_at = [\"0 %\", \"25 %\", \"50 %\"]\n")
                                  .what()),
                  "output.frames_at[2] = 50 % is beyond stroke.final_reduction = \"35 %\"; each "
                  "frame must be in [0 %, 35 %]");
  // The default (empty: every 2 %) fits any stroke.
  EXPECT_TRUE(Case::from_string("[stroke]\nfinal_reduction = \"35 %\"\n", "f.toml")
                  .quantity_list("output.frames_at")
                  .empty());
  EXPECT_CONTAINS(std::string(error_of("[output]\nframes_at = [\"25 %\", \"10 %\"]\n").what()),
                  "must be ascending without repeats");
  // The last frame exactly at the final reduction is fine, however it is written.
  const Case c = Case::from_string(
      "[stroke]\nfinal_reduction = \"35 %\"\n[output]\nframes_at = [\"0 %\", \"35%\"]\n", "f.toml");
  EXPECT_EQ(c.quantity_list("output.frames_at").size(), 2u);
}

TEST(CaseCrossChecks, HeartbeatBelowAQuarterOfLiveness) {
  EXPECT_CONTAINS(std::string(error_of("[transport]\nheartbeat = \"3 s\"\n").what()),
                  "transport.heartbeat = \"3 s\" must be below transport.liveness / 4 = 2.5 s");
  EXPECT_NO_THROW(
      Case::from_string("[transport]\nheartbeat = \"3 s\"\nliveness = \"1 min\"\n", "t.toml"));
}

TEST(CaseCrossChecks, ExecutableOrEndpointNotBoth) {
  EXPECT_CONTAINS(
      std::string(
          error_of("[dem]\nexecutable = \"/bin/dem\"\nendpoint = \"tcp://127.0.0.1:9\"\n").what()),
      "dem.endpoint = \"tcp://127.0.0.1:9\" and dem.executable = \"/bin/dem\" are both set");
}

// ------------------------------------------------------------------ overrides

TEST(CaseOverrides, ParsedByTheKeysKind) {
  const Case c = Case::from_string(
      "[grains]\ncount = 300\n", "o.toml",
      {"grains.solid_fraction=85%", "grains.count=200", "contact.method=perram-wertheim",
       "output.plots=false", "output.frames_at=[0%,25%, 40 %]", "metrics.grid=[8,2]",
       "contact.friction=0.25", "time.time_step=1e-7 s", "fem.endpoint='tcp://127.0.0.1:5555'",
       " run.seed = 7 "});
  EXPECT_DOUBLE_EQ(c.quantity("grains.solid_fraction"), 0.85);
  EXPECT_EQ(c.integer("grains.count"), 200);  // the override wins over the file
  EXPECT_EQ(c.origin("grains.count"), Case::Origin::kOverride);
  EXPECT_EQ(c.string("contact.method"), "perram-wertheim");
  EXPECT_FALSE(c.boolean("output.plots"));
  EXPECT_EQ(c.quantity_list("output.frames_at"), (std::vector<double>{0.0, 0.25, 0.4}));
  EXPECT_EQ(c.integer_list("metrics.grid"), (std::vector<std::int64_t>{8, 2}));
  EXPECT_DOUBLE_EQ(c.number("contact.friction"), 0.25);
  ASSERT_TRUE(c.has("time.time_step"));
  EXPECT_DOUBLE_EQ(c.quantity("time.time_step"), 1e-7);
  EXPECT_EQ(c.string("fem.endpoint"), "tcp://127.0.0.1:5555");
  EXPECT_EQ(c.integer("run.seed"), 7);
  EXPECT_EQ(c.overrides().size(), 10u);
  EXPECT_EQ(c.overrides()[0], "grains.solid_fraction=85%");
  EXPECT_EQ(c.origin("grains.shape"), Case::Origin::kDefault);
}

TEST(CaseOverrides, LaterOverrideWins) {
  const Case c = Case::from_string("", "o.toml", {"grains.count=200", "grains.count=300"});
  EXPECT_EQ(c.integer("grains.count"), 300);
}

struct BadOverride {
  const char* override_text;
  const char* fragment;
};

class InvalidOverride : public ::testing::TestWithParam<BadOverride> {};

TEST_P(InvalidOverride, RejectedLikeTheFile) {
  const BadOverride& b = GetParam();
  const CaseError e = error_of("", {b.override_text});
  const std::string what = e.what();
  EXPECT_CONTAINS(what, std::string("override '") + b.override_text + "': ");
  EXPECT_CONTAINS(what, b.fragment);
}

INSTANTIATE_TEST_SUITE_P(
    Overrides, InvalidOverride,
    ::testing::Values(
        BadOverride{"grains.solid_fraction=120%",
                    "grains.solid_fraction = 120 %: must be in (0 %, 95 %]"},
        BadOverride{"grains.solid_fraction=85", "missing unit; expected a percentage"},
        BadOverride{"grains.count=abc",
                    "grains.count = 'abc': wrong type (a string); expected an "
                    "integer such as 500"},
        BadOverride{"grains.count=2.5", "grains.count = 2.5: wrong type (a float)"},
        BadOverride{"grains.cout=5", "unknown key 'grains.cout'; did you mean 'grains.count'?"},
        BadOverride{"grain.count=5", "unknown section [grain]; did you mean [grains]?"},
        BadOverride{"count=5", "'count' is not section.key"},
        BadOverride{"grains.count", "expected section.key=value"},
        BadOverride{"contact.method=perram",
                    "contact.method = 'perram': must be one of "
                    "common-normal, perram-wertheim"},
        BadOverride{"contact.normal_stiffness=65 MNmm", "unknown unit 'MNmm'"},
        BadOverride{"grains.density=65 MN/mm",
                    "unit has the dimension of force/length; expected "
                    "a density such as '0.00786 g/mm^3'"},
        BadOverride{"output.plots=yes",
                    "output.plots = 'yes': wrong type (a string); expected "
                    "true or false"},
        BadOverride{"output.frames_at=[0%,25mm]", "output.frames_at[1] = '25mm'"},
        BadOverride{"output.frames_at=25%", "expected a list of percentages"},
        BadOverride{"metrics.grid=[4,4,4]", "must have 2 elements"}));

TEST(CaseOverrides, FileAndOverrideErrorsReportedTogether) {
  const CaseError e = error_of("[grains]\ncount = -1\n", {"contact.friction=20"});
  ASSERT_EQ(e.errors().size(), 2u);
  EXPECT_CONTAINS(e.errors()[0], "test.toml:2: grains.count = -1");
  EXPECT_CONTAINS(e.errors()[1],
                  "override 'contact.friction=20': contact.friction = 20: must "
                  "be in [0, 10]");
}

TEST(CaseOverrides, CanRepairAnInvalidFileValue) {
  // Validation is of the effective value: an override replaces the file's bad one.
  const Case c = Case::from_string("[grains]\ncount = -1\n", "r.toml", {"grains.count=10"});
  EXPECT_EQ(c.integer("grains.count"), 10);
}

// ------------------------------------------------------------------ accessors

TEST(CaseAccessors, MisuseIsALogicError) {
  const Case c = Case::from_string("", "a.toml");
  EXPECT_THROW(c.quantity("grains.count"), std::logic_error);
  EXPECT_THROW(c.integer("grains.nope"), std::logic_error);
  EXPECT_THROW(c.quantity("time.time_step"), std::logic_error);  // unset
  EXPECT_THROW(c.string("fem.executable"), std::logic_error);    // unset
  EXPECT_THROW(c.number("grains.count"), std::logic_error);
  EXPECT_THROW(c.integer_list("output.frames_at"), std::logic_error);
  EXPECT_NO_THROW(c.has("time.time_step"));
}

// ------------------------------------------------------------------ resolved and described

// Every key has the same effective value in both cases.
void expect_same_values(const Case& a, const Case& b) {
  for (const auto& spec : case_schema()) {
    const std::string k = spec.full_name();
    ASSERT_EQ(a.has(k), b.has(k)) << k;
    if (!a.has(k)) continue;
    switch (spec.kind) {
      case KeyKind::kQuantity:
      case KeyKind::kPercent:
        EXPECT_EQ(a.quantity(k), b.quantity(k)) << k;
        break;
      case KeyKind::kNumber:
        EXPECT_EQ(a.number(k), b.number(k)) << k;
        break;
      case KeyKind::kInteger:
        EXPECT_EQ(a.integer(k), b.integer(k)) << k;
        break;
      case KeyKind::kEnum:
      case KeyKind::kString:
        EXPECT_EQ(a.string(k), b.string(k)) << k;
        break;
      case KeyKind::kBool:
        EXPECT_EQ(a.boolean(k), b.boolean(k)) << k;
        break;
      case KeyKind::kPercentList:
        EXPECT_EQ(a.quantity_list(k), b.quantity_list(k)) << k;
        break;
      case KeyKind::kIntegerList:
        EXPECT_EQ(a.integer_list(k), b.integer_list(k)) << k;
        break;
    }
  }
}

// ------------------------------------------------------------------ derived values

// geometry.magnet_aspect_ratio [3.4] resizes the magnet at the size the case states: the area
// w h in plane strain, the volume pi w^2 h / 4 axisymmetric (w the diameter); unset, the stated
// width and height stay exactly as they are.
TEST(CaseDerived, MagnetAspectRatioResizesAtTheStatedSize) {
  const std::string file = "[geometry]\nmagnet_width = \"2 cm\"\nmagnet_height = \"15 mm\"\n";
  const Case as_is = Case::from_string(file, "x.toml");
  EXPECT_FALSE(as_is.has("geometry.magnet_aspect_ratio"));
  EXPECT_EQ(as_is.quantity("geometry.magnet_width"), 0.02);
  EXPECT_EQ(as_is.quantity("geometry.magnet_height"), 0.015);
  for (const double xi : {0.33, 1.0, 3.0}) {
    const std::string set = "geometry.magnet_aspect_ratio=" + format_double(xi);
    const Case plane = Case::from_string(file, "x.toml", {set});
    const double w = plane.quantity("geometry.magnet_width");
    const double h = plane.quantity("geometry.magnet_height");
    EXPECT_NEAR(h / w, xi, 1e-15 * xi);
    EXPECT_NEAR(w * h, 0.02 * 0.015, 1e-14 * 0.02 * 0.015);
    const Case axi =
        Case::from_string(file, "x.toml", {set, "geometry.dimension=\"axisymmetric\""});
    const double d = axi.quantity("geometry.magnet_width");
    const double ha = axi.quantity("geometry.magnet_height");
    EXPECT_NEAR(ha / d, xi, 1e-15 * xi);
    EXPECT_NEAR(d * d * ha, 0.02 * 0.02 * 0.015, 1e-14 * 0.02 * 0.02 * 0.015);  // cbrt: ulps
    // The resolved case keeps the stated text and the ratio, so it loads back bit for bit.
    const std::string r = plane.resolved_toml();
    EXPECT_CONTAINS(r, "magnet_width = \"2 cm\"  # " + format_short(w) +
                           " m; text as stated, value set by geometry.magnet_aspect_ratio");
    expect_same_values(plane, Case::from_string(r, "y.toml"));
    EXPECT_CONTAINS(plane.describe(),
                    "[text as stated, value set by geometry.magnet_aspect_ratio]");
  }
  EXPECT_CONTAINS(std::string(error_of("[geometry]\nmagnet_aspect_ratio = 0\n").what()),
                  "geometry.magnet_aspect_ratio = 0: must be in [0.05, 20]");
  EXPECT_CONTAINS(std::string(error_of("[geometry]\nmagnet_aspect_ratio = 100\n").what()),
                  "geometry.magnet_aspect_ratio = 100: must be in [0.05, 20]");
  EXPECT_CONTAINS(std::string(error_of("[geometry]\nmagnet_aspect_ratio = \"3\"\n").what()),
                  "geometry.magnet_aspect_ratio = '3': wrong type");
}

TEST(CaseResolved, RoundTripsToTheSameEffectiveValues) {
  const std::string text =
      "[run]\nseed = 42\n[grains]\ndensity = \"7.86 mg/mm^3\"\naspect_ratio = 2.9\n"
      "[contact]\nnormal_stiffness = \"65000 N/mm\"\ntolerance = 1.5e-11\n"
      "[time]\nmass_scaling = 3.3e9\n[fem]\nexecutable = \"/opt/fem \\\"x\\\"\"\n";
  const Case a = Case::from_string(text, "cases/round.toml",
                                   {"grains.solid_fraction=87%", "output.frames_at=[0%, 20 %]",
                                    "time.time_step=2.5e-8 s", "metrics.grid=[5,3]"});
  const std::string resolved = a.resolved_toml();
  const Case b = Case::from_string(resolved, "elsewhere/other-name.toml");
  expect_same_values(a, b);
  EXPECT_EQ(b.string("run.name"), "round");  // written out, not re-derived from the new stem
  EXPECT_EQ(b.string("fem.executable"), "/opt/fem \"x\"");
  // And once more: resolving is idempotent.
  const auto body = [](const std::string& r) { return r.substr(r.find("\n[run]")); };
  EXPECT_EQ(body(Case::from_string(b.resolved_toml(), "x.toml").resolved_toml()),
            body(b.resolved_toml()));
}

TEST(CaseResolved, DefaultsRoundTripAndCarryUnitsAndSi) {
  const Case a = Case::from_string("", "d.toml");
  const std::string r = a.resolved_toml();
  expect_same_values(a, Case::from_string(r, "other.toml"));
  EXPECT_CONTAINS(r, "normal_stiffness = \"65 MN/mm\"  # 65000000000 N/m; default");
  EXPECT_CONTAINS(r, "density = \"0.00786 g/mm^3\"  # 7860 kg/m^3; default");
  EXPECT_CONTAINS(r, "# time_step: unset (default)");
  EXPECT_CONTAINS(r, "max_message_size = 256  # MiB; default");
  EXPECT_CONTAINS(r, "[transport]");
}

// A line "  <key>   <rest>" of describe(): the key, padding, then exactly `rest`.
bool has_line(const std::string& text, const std::string& key, const std::string& rest) {
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) {
    const auto start = line.find_first_not_of(' ');
    if (start == std::string::npos || line.compare(start, key.size(), key) != 0) continue;
    const auto value = line.find_first_not_of(' ', start + key.size());
    if (value != start + key.size() && value != std::string::npos && line.substr(value) == rest)
      return true;
  }
  return false;
}

TEST(CaseDescribe, MarksDefaultsAndOverrides) {
  const Case c =
      Case::from_string("[grains]\ncount = 300\n", "cases/desc.toml", {"contact.friction=0.2"});
  const std::string d = c.describe();
  EXPECT_CONTAINS(d, "case 'desc' from cases/desc.toml with overrides: contact.friction=0.2");
  EXPECT_CONTAINS(d, "[grains]");
  // Columns are padded to the longest key: match the words, not the spacing.
  EXPECT_TRUE(has_line(d, "count", "= 300")) << d;  // from the file: unmarked
  EXPECT_CONTAINS(d, "= \"0.00786 g/mm^3\"  = 7860 kg/m^3   [default]");
  EXPECT_CONTAINS(d, "= 0.2   [override]");
  EXPECT_TRUE(has_line(d, "time_step", "= (unset)   [default]")) << d;
}

TEST(CaseText, KeepsTheFileAsGiven) {
  const std::string text = "# comment\n[grains]\ncount = 12  # few\n";
  const Case c = Case::from_string(text, "t.toml");
  EXPECT_EQ(c.text(), text);
  EXPECT_EQ(c.source(), "t.toml");
}

}  // namespace
}  // namespace mushy

namespace mushy {
namespace {

TEST(FidelityPreset, ReplacesTheFilesKnobsAndYieldsToSet) {
  const std::string file = "[time]\nmass_scaling = 1e8\nsafety = 0.3\n";
  const Case as_written = Case::from_string(file, "p.toml", {"run.fidelity=case"});
  EXPECT_DOUBLE_EQ(as_written.number("time.mass_scaling"), 1e8);
  EXPECT_EQ(as_written.origin("time.mass_scaling"), Case::Origin::kFile);
  for (const char* name : {"fast", "default", "accurate"}) {
    SCOPED_TRACE(name);
    const auto* preset = fidelity_preset(name);
    ASSERT_NE(preset, nullptr);
    const Case c = Case::from_string(file, "p.toml", {std::string("run.fidelity=") + name});
    for (const auto& p : *preset) {
      const KeySpec* spec = find_key_spec(p.key);
      ASSERT_NE(spec, nullptr) << p.key;
      EXPECT_NE(spec->knob, Knob::kNone) << p.key << ": a preset sets approximation knobs only";
      EXPECT_EQ(c.origin(p.key), Case::Origin::kPreset) << p.key;
      const Case by_hand = Case::from_string("", "p.toml", {p.key + "=" + p.toml});
      EXPECT_EQ(c.number(p.key), by_hand.number(p.key)) << p.key;
    }
    // --set still changes one knob.
    const Case set = Case::from_string(
        file, "p.toml", {std::string("run.fidelity=") + name, "time.mass_scaling=12345"});
    EXPECT_DOUBLE_EQ(set.number("time.mass_scaling"), 12345);
    EXPECT_EQ(set.origin("time.mass_scaling"), Case::Origin::kOverride);
  }
  // The presets are ordered: each one is at least as accurate as the one before in every knob.
  const auto* fast = fidelity_preset("fast");
  const auto* accurate = fidelity_preset("accurate");
  for (const auto& f : *fast) {
    for (const auto& a : *accurate) {
      if (f.key == a.key && find_key_spec(f.key)->knob == Knob::kSmallerIsAccurate) {
        EXPECT_LE(std::stod(a.toml), std::stod(f.toml)) << f.key;
      }
    }
  }
  EXPECT_EQ(fidelity_preset("case"), nullptr);
}

TEST(FidelityPreset, AnUnknownPresetIsRefusedNamingTheAllowedOnes) {
  try {
    (void)Case::from_string("[run]\nfidelity = \"best\"\n", "p.toml");
    FAIL();
  } catch (const CaseError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("run.fidelity"), std::string::npos) << what;
    EXPECT_NE(what.find("accurate"), std::string::npos) << what;
  }
}

}  // namespace
}  // namespace mushy
