// The quasi-static watch (time.max_inertial_number, time.on_inertial_excess): the keys as the
// case gives them, a warning once at the first excess, an error that names the key and the
// knob, NaN (not reported) never an excess, and the last / largest values it reports.
#include "orchestrator/quasi_static_watch.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "orchestrator/results/quasi_static.h"
#include "support/case.h"

namespace mushy::orchestrator {
namespace {

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::string load_error(const std::vector<std::string>& overrides) {
  try {
    Case::from_string("", "t.toml", overrides);
  } catch (const CaseError& e) {
    std::string all;
    for (const auto& m : e.errors()) all += m + "\n";
    return all;
  }
  return "";
}

TEST(QuasiStaticWatch, KeysDefaultToNoCheckAndWarn) {
  EXPECT_FALSE(inertial_limit(Case::from_string("", "t.toml")).has_value());
  const auto warn =
      inertial_limit(Case::from_string("", "t.toml", {"time.max_inertial_number=2e-3"}));
  ASSERT_TRUE(warn.has_value());
  EXPECT_EQ(warn->max, 2e-3);
  EXPECT_FALSE(warn->error);
  const auto error = inertial_limit(Case::from_string(
      "", "t.toml", {"time.max_inertial_number=0.5", "time.on_inertial_excess=error"}));
  ASSERT_TRUE(error.has_value());
  EXPECT_EQ(error->max, 0.5);
  EXPECT_TRUE(error->error);
}

TEST(QuasiStaticWatch, BadValuesAreRefusedNamingTheKey) {
  for (const char* v : {"0", "-1e-3"}) {
    const std::string e = load_error({std::string("time.max_inertial_number=") + v});
    EXPECT_TRUE(contains(e, "time.max_inertial_number")) << v << ": " << e;
  }
  const std::string e = load_error({"time.on_inertial_excess=stop"});
  EXPECT_TRUE(contains(e, "time.on_inertial_excess")) << e;
  EXPECT_TRUE(contains(e, "warn") && contains(e, "error")) << e;
}

TEST(QuasiStaticWatch, WithoutALimitItOnlyTracksLastAndLargest) {
  QuasiStaticWatch w(std::nullopt);
  EXPECT_EQ(w.summary(), "");
  EXPECT_FALSE(w.observe(1, 0.2, 0.1));
  EXPECT_FALSE(w.observe(2, std::nan(""), 0.3));  // not reported: neither counts nor erases
  EXPECT_FALSE(w.observe(3, 0.05, 0.01));
  EXPECT_EQ(w.largest_inertial_number(), 0.2);
  EXPECT_EQ(w.last_inertial_number(), 0.05);
  EXPECT_EQ(w.largest_energy_ratio(), 0.3);
  EXPECT_EQ(w.last_energy_ratio(), 0.01);
  const std::string s = w.summary();
  EXPECT_TRUE(contains(s, "largest 0.2 at increment 1")) << s;
  EXPECT_TRUE(contains(s, "largest 0.3 at increment 2")) << s;
  EXPECT_TRUE(contains(s, "did NOT stay quasi-static")) << s;
}

TEST(QuasiStaticWatch, StaysQuietBelowAndAtTheLimit) {
  QuasiStaticWatch w(InertialLimit{1e-3, false});
  EXPECT_FALSE(w.observe(1, 5e-4, 1e-3));
  EXPECT_FALSE(w.observe(2, 1e-3, 1e-3));  // exceeding means above, not at
  EXPECT_FALSE(w.observe(3, std::nan(""), std::nan("")));
  EXPECT_TRUE(contains(w.summary(), "stayed quasi-static")) << w.summary();
}

TEST(QuasiStaticWatch, WarnsOnceNamingIncrementValueLimitAndKnob) {
  QuasiStaticWatch w(InertialLimit{1e-3, false});
  EXPECT_FALSE(w.observe(1, 5e-4, 0.0));
  const auto first = w.observe(2, 2.5e-3, 0.0);
  ASSERT_TRUE(first.has_value());
  for (const char* part : {"increment 2", "I = 0.0025", "time.max_inertial_number = 0.001",
                           "time.mass_scaling", "die speed"})
    EXPECT_TRUE(contains(*first, part)) << part << " in: " << *first;
  EXPECT_FALSE(w.observe(3, 4e-3, 0.0)) << "a second excess is not warned again";
  EXPECT_EQ(w.largest_inertial_number(), 4e-3);
}

TEST(QuasiStaticWatch, ErrorThrowsNamingTheKey) {
  QuasiStaticWatch w(InertialLimit{1e-3, true});
  EXPECT_FALSE(w.observe(1, 1e-4, 0.0));
  try {
    w.observe(2, 0.02, 0.0);
    FAIL() << "no InertialExcess";
  } catch (const InertialExcess& e) {
    const std::string m = e.what();
    for (const char* part : {"increment 2", "0.02", "time.max_inertial_number",
                             "time.on_inertial_excess = error", "time.mass_scaling"})
      EXPECT_TRUE(contains(m, part)) << part << " in: " << m;
  }
}

TEST(QuasiStaticVerdict, NamesTheBoundAndTheIncrement) {
  EXPECT_TRUE(contains(results::quasi_static_verdict(1e-3, 4), "stayed quasi-static"));
  const std::string above = results::quasi_static_verdict(0.03, 4);
  EXPECT_TRUE(contains(above, "did NOT stay quasi-static")) << above;
  EXPECT_TRUE(contains(above, "increment 4")) << above;
  EXPECT_TRUE(contains(results::quasi_static_verdict(std::nan(""), 0), "unknown"));
}

}  // namespace
}  // namespace mushy::orchestrator
