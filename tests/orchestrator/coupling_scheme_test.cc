// The coupling schemes behind run.mode, without services: which services each mode starts,
// what it names as the interface's source, and the flat dies of mode none.
#include "orchestrator/scheme/coupling_scheme.h"

#include <gtest/gtest.h>

#include "orchestrator/scheme/stroke_services.h"

namespace mushy::orchestrator {
namespace {

const std::string kCase = R"(
[run]
name = "scheme_test"
[geometry]
magnet_width = "4 mm"
magnet_height = "5 mm"
[stroke]
final_reduction = "20 %"
increments = 4
[grains]
count = 20
[output]
frames_at = ["0 %", "20 %"]
[liquid]
cavity_bulk_modulus = "1e7 MPa"
)";

Case make_case(const std::string& mode) {
  std::vector<std::string> sets{"run.mode=" + mode};
  if (mode == "replay") sets.push_back("run.replay_from=/nonexistent/results.h5");
  return Case::from_string(kCase, "scheme_test.toml", sets);
}

TEST(CouplingScheme, EachModeStartsTheServicesItNeeds) {
  struct Expect {
    const char* mode;
    bool fem, dem;
  };
  for (const Expect& e : {Expect{"one-way", true, true}, Expect{"two-way-explicit", true, true},
                          Expect{"two-way-implicit", true, true}, Expect{"fem-only", true, false},
                          Expect{"none", false, true}, Expect{"replay", false, true}}) {
    const Case c = make_case(e.mode);
    const RunSettings settings = make_run_settings(c);
    const auto scheme = make_coupling_scheme(c, settings);
    EXPECT_EQ(scheme->uses_fem(), e.fem) << e.mode;
    EXPECT_EQ(scheme->uses_dem(), e.dem) << e.mode;
  }
}

TEST(CouplingScheme, WithoutAnFemTheSourceIsNamedByTheMode) {
  ProgressLine progress(false);
  for (const char* mode : {"none", "replay"}) {
    const Case c = make_case(mode);
    const RunSettings settings = make_run_settings(c);
    StrokeServices services(settings, progress);
    EXPECT_EQ(make_coupling_scheme(c, settings)->fem_backend(services), mode);
  }
}

// Mode none: the set-up has the dies at 0 % and no outline; the grains are packed in the
// billet's outline, the rectangle width × height on the lower die.
TEST(CouplingScheme, FlatDiesStartAtTheBilletAndPackInItsOutline) {
  const Case c = make_case("none");
  const RunSettings settings = make_run_settings(c);
  ProgressLine progress(false);
  StrokeServices services(settings, progress);
  const auto scheme = make_coupling_scheme(c, settings);
  const v1::SetupReply setup = scheme->set_up(services);
  EXPECT_EQ(setup.interface().coords_size(), 0);
  EXPECT_DOUBLE_EQ(setup.interface().lower_die(), 0.0);
  EXPECT_DOUBLE_EQ(setup.interface().upper_die(), 5e-3);
  const v1::InterfaceState outline = scheme->packing_interface(setup.interface());
  ASSERT_EQ(outline.coords_size(), 8);
  double x0 = 1, x1 = -1, y0 = 1, y1 = -1;
  for (int i = 0; i < 8; i += 2) {
    x0 = std::min(x0, outline.coords(i));
    x1 = std::max(x1, outline.coords(i));
    y0 = std::min(y0, outline.coords(i + 1));
    y1 = std::max(y1, outline.coords(i + 1));
  }
  EXPECT_DOUBLE_EQ(x1 - x0, 4e-3);
  EXPECT_DOUBLE_EQ(y0, 0.0);
  EXPECT_DOUBLE_EQ(y1, 5e-3);
  EXPECT_EQ(scheme->summary(4), "");
}

// Mode two-way-implicit closes the stroke with its iterate count (zero before any increment).
TEST(CouplingScheme, ImplicitSummaryNamesTheUpdate) {
  const Case c = make_case("two-way-implicit");
  const RunSettings settings = make_run_settings(c);
  const std::string s = make_coupling_scheme(c, settings)->summary(0);
  EXPECT_NE(s.find("coupling (" + settings.coupling.acceleration), std::string::npos) << s;
  EXPECT_NE(s.find("0 iterates over 0 increments, 0 not converged"), std::string::npos) << s;
}

}  // namespace
}  // namespace mushy::orchestrator
