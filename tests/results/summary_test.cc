// The text summary: A interpolated at every 5 % of reduction for a known linear series, only up
// to the final reduction; the 4 × 4 distribution, top row first; the wall-time split.
#include "orchestrator/results/summary.h"

#include <gtest/gtest.h>

#include <fstream>
#include <numbers>
#include <sstream>

#include "tests/results/synthetic_run.h"

namespace mushy::results::testing {
namespace {

std::vector<std::string> lines_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::vector<double> numbers_in(const std::string& line) {
  std::istringstream in(line);
  std::vector<double> v;
  for (std::string tok; in >> tok;) {
    try {
      size_t used = 0;
      const double d = std::stod(tok, &used);
      if (used == tok.size()) v.push_back(d);
    } catch (const std::exception&) {
    }
  }
  return v;
}

size_t find_line(const std::vector<std::string>& lines, const std::string& start) {
  for (size_t i = 0; i < lines.size(); ++i) {
    if (lines[i].find(start) != std::string::npos) return i;
  }
  ADD_FAILURE() << "no line containing \"" << start << "\"";
  return lines.size();
}

class SummaryTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir("summary");
    write_run(dir_ / "run.h5", run_);  // reduction 0.07 k, k = 0..6; A = 0.6 + 0.5 r
    write_summary(dir_ / "run.h5", dir_ / "summary.txt");
    lines_ = lines_of(dir_ / "summary.txt");
  }
  std::filesystem::path dir_;
  SyntheticRun run_;
  std::vector<std::string> lines_;
};

TEST_F(SummaryTest, HeaderNamesTheRun) {
  ASSERT_FALSE(lines_.empty());
  EXPECT_NE(lines_[0].find("synthetic"), std::string::npos);
  EXPECT_NE(lines_[find_line(lines_, "backends")].find("kinematic"), std::string::npos);
  EXPECT_NE(lines_[find_line(lines_, "seed")].find("42"), std::string::npos);
  EXPECT_EQ(numbers_in(lines_[find_line(lines_, "grains")]), std::vector<double>{kGrains});
  EXPECT_EQ(numbers_in(lines_[find_line(lines_, "relaxation steps")]), std::vector<double>{12345});
}

// What the frames cost: their count, spacing and bytes (frames at 0, 21 and 42 %), and the file.
TEST_F(SummaryTest, StatesTheFramesStoredAndWhatTheyCost) {
  const std::string frames = lines_[find_line(lines_, "frames  ")];
  EXPECT_NE(frames.find("3 stored, every 21 % of reduction"), std::string::npos) << frames;
  // Five grains of 17 doubles and an 8-node interface per frame, plus the liquid-free rest:
  // a few kB, stated per frame and in all.
  const auto n = numbers_in(frames);  // 3, 21, MB in all, kB each
  ASSERT_EQ(n.size(), 4u) << frames;
  EXPECT_NEAR(n[2] * 1e3, 3 * n[3], 0.01 * n[2] * 1e3) << frames;
  EXPECT_GT(n[3], 5 * 17 * 8 / 1e3) << "at least the grains' doubles";
  const std::string file = lines_[find_line(lines_, "results.h5  ")];
  const double bytes = static_cast<double>(std::filesystem::file_size(dir_ / "run.h5"));
  EXPECT_NEAR(numbers_in(file).back() * 1e6, bytes, 0.01 * bytes) << file;
}

TEST_F(SummaryTest, AlignmentIsInterpolatedAtEveryFivePercentUpToTheFinalReduction) {
  const size_t head = find_line(lines_, "reduction %");
  // Final reduction 42 %: rows at 0, 5, ..., 40, none at 45.
  for (int step = 0; step <= 8; ++step) {
    const auto v = numbers_in(lines_.at(head + 1 + step));
    ASSERT_GE(v.size(), 2u) << lines_[head + 1 + step];
    const double t = 0.05 * step;
    EXPECT_NEAR(v[0], 100 * t, 1e-9);
    EXPECT_NEAR(v[1], 0.6 + 0.5 * t, 1e-4) << "A at " << 100 * t << " %";
    if (step > 0 && t >= 0.07) {
      // C = 0.02 k = (0.02 / 0.07) r; cropped A = A + 0.01 (both start at increment 1).
      ASSERT_EQ(v.size(), 5u) << lines_[head + 1 + step];
      EXPECT_NEAR(v[2], 0.61 + 0.5 * t, 1e-4);
      EXPECT_NEAR(v[3], 0.02 / 0.07 * t, 1e-4);
      EXPECT_NEAR(v[4], 1 + t / 0.07, 1e-4);  // MPa
    }
  }
  EXPECT_TRUE(lines_.at(head + 10).empty())
      << "a row past the final reduction: " << lines_[head + 10];
}

// The synthetic run reports I = 1e-4 k and an energy ratio of 1e-3 at increments k = 1..6: at
// the end and at its largest 6e-4 (increment 6), below the quasi-static bound 1e-3.
TEST_F(SummaryTest, StatesTheInertialNumberAndWhetherTheRunStayedQuasiStatic) {
  const size_t head = find_line(lines_, "Quasi-static watch");
  ASSERT_LT(head + 3, lines_.size());
  const std::string inertial = lines_[head + 1], energy = lines_[head + 2];
  EXPECT_NE(inertial.find("inertial number I"), std::string::npos) << inertial;
  EXPECT_EQ(numbers_in(inertial), (std::vector<double>{6e-4, 6e-4, 6})) << inertial;
  EXPECT_NE(energy.find("kinetic / elastic energy"), std::string::npos) << energy;
  const auto e = numbers_in(energy);
  ASSERT_EQ(e.size(), 3u) << energy;
  EXPECT_EQ(e[0], 1e-3);
  EXPECT_EQ(e[1], 1e-3);
  EXPECT_NE(lines_[head + 3].find("the run stayed quasi-static"), std::string::npos)
      << lines_[head + 3];
}

TEST_F(SummaryTest, FinalDistributionIsPrintedTopRowFirst) {
  const size_t head = find_line(lines_, "Distribution of A at the end");
  EXPECT_NE(lines_[head].find("4 x 4"), std::string::npos);
  for (int printed = 0; printed < kGrid; ++printed) {
    const int row = kGrid - 1 - printed;  // the magnet's top first
    const auto v = numbers_in(lines_.at(head + 1 + printed));
    ASSERT_EQ(v.size(), size_t{kGrid}) << lines_[head + 1 + printed];
    for (int col = 0; col < kGrid; ++col) {
      EXPECT_NEAR(v[col], grid_alignment(run_.increments, row, col), 5e-4);
    }
  }
  const size_t counts = find_line(lines_, "grains per cell");
  EXPECT_EQ(numbers_in(lines_.at(counts + 1)),
            (std::vector<double>{18, 19, 20, 21}));  // row 3: 12..15 + k = 6
}

TEST_F(SummaryTest, WallTimeSplitAndTransportShare) {
  // Sums over k = 1..6 (21): FEM 2.1 s, DEM 4.2 s, transport 1.05 s, total 7.56 s.
  EXPECT_NEAR(numbers_in(lines_[find_line(lines_, "  FEM   ")])[0], 2.1, 1e-3);
  EXPECT_NEAR(numbers_in(lines_[find_line(lines_, "  DEM   ")])[0], 4.2, 1e-3);
  EXPECT_NEAR(numbers_in(lines_[find_line(lines_, "  transport   ")])[0], 1.05, 1e-3);
  EXPECT_NEAR(numbers_in(lines_[find_line(lines_, "  total ")])[0], 7.56, 1e-3);
  EXPECT_NEAR(numbers_in(lines_[find_line(lines_, "transport share")])[0], 100 * 1.05 / 7.56, 0.05);
}

TEST_F(SummaryTest, RejectsAStepOutsideZeroToOne) {
  EXPECT_THROW(write_summary(dir_ / "run.h5", dir_ / "x.txt", 0.0), std::invalid_argument);
  EXPECT_THROW(write_summary(dir_ / "run.h5", dir_ / "x.txt", 1.5), std::invalid_argument);
}

TEST(BilletSummaryTest, LiquidTableEveryFivePercent) {
  const auto dir = scratch_dir("summary_billet");
  SyntheticRun run;
  run.billet = true;
  write_run(dir / "run.h5", run);
  write_summary(dir / "run.h5", dir / "summary.txt");
  const auto lines = lines_of(dir / "summary.txt");
  EXPECT_NE(lines[find_line(lines, "mode")].find("none"), std::string::npos);
  const size_t head = find_line(lines, "V / V0");
  ASSERT_LT(head, lines.size());
  EXPECT_NE(lines[head].find("(MPa)"), std::string::npos) << "mean pressures reach 0.7 MPa";
  // The liquid is reported from increment 1 (7 %): V / V0 = (1 - 0.01 k) / 0.99, active cells
  // 40 + k, mean pressure 0.1 (k + 1) MPa, with k = r / 0.07; "-" before the first report.
  for (int step = 0; step <= 8; ++step) {
    const double t = 0.05 * step, k = t / 0.07;
    const auto v = numbers_in(lines.at(head + 1 + step));
    SCOPED_TRACE(lines[head + 1 + step]);
    ASSERT_FALSE(v.empty());
    EXPECT_NEAR(v[0], 100 * t, 1e-9);
    if (t < 0.07) {
      EXPECT_EQ(v.size(), 1u);
      continue;
    }
    ASSERT_EQ(v.size(), 4u);
    EXPECT_NEAR(v[1], (1 - 0.01 * k) / 0.99, 1e-4);
    EXPECT_NEAR(v[2], 40 + k, 0.5);
    EXPECT_NEAR(v[3], 0.1 * (k + 1), 1e-4);
  }
  ASSERT_NE(lines.at(head + 10).find("rebuilt"), std::string::npos) << lines[head + 10];
  EXPECT_EQ(numbers_in(lines[head + 10]), std::vector<double>{6});  // the last count
  // Triangulation 0.001 k and pressure 0.002 k s summed over k = 1..6.
  const auto times = numbers_in(lines.at(head + 11));
  ASSERT_EQ(times.size(), 2u) << lines[head + 11];
  EXPECT_NEAR(times[0], 0.021, 1e-6);
  EXPECT_NEAR(times[1], 0.042, 1e-6);
}

TEST(BilletSummaryTest, NoLiquidTableWithoutLiquidData) {
  const auto dir = scratch_dir("summary_no_liquid");
  write_run(dir / "run.h5", SyntheticRun{});
  write_summary(dir / "run.h5", dir / "summary.txt");
  for (const auto& l : lines_of(dir / "summary.txt")) {
    EXPECT_EQ(l.find("Liquid cells"), std::string::npos) << l;
  }
}

TEST(FemSummaryTest, PeakLoadFinalPressureRemeshesAndWorstMeshQuality) {
  const auto dir = scratch_dir("summary_fem");
  SyntheticRun run;
  run.fem_mesh = true;
  run.die_angle = 2.0 * std::numbers::pi / 180;
  write_run(dir / "run.h5", run);
  write_summary(dir / "run.h5", dir / "summary.txt");
  const auto lines = lines_of(dir / "summary.txt");
  ASSERT_LT(find_line(lines, "Capsule FEM"), lines.size());
  EXPECT_NEAR(numbers_in(lines[find_line(lines, "die angle")]).at(0), 2.0, 1e-9);
  // Die load 1e3 k (8 - k) N: 16 kN at k = 4 (28 %), where the dies have closed by
  // (h0 + 2 wall) r.
  const auto peak = numbers_in(lines[find_line(lines, "peak die load")]);
  ASSERT_EQ(peak.size(), 3u) << lines[find_line(lines, "peak die load")];
  EXPECT_NEAR(peak[0], 16.0, 1e-9);
  EXPECT_NEAR(peak[1], 28.0, 1e-9);
  EXPECT_NEAR(peak[2], 1e3 * die_stroke(run, 4), 5e-4);
  // Magnet pressure 2 MPa k: 12 MPa at 42 %.
  EXPECT_EQ(numbers_in(lines[find_line(lines, "final magnet pressure")]),
            (std::vector<double>{12, 42}));
  EXPECT_EQ(numbers_in(lines[find_line(lines, "remeshes")]), std::vector<double>{1});
  // Quality 1 - 0.05 k before the remesh at 4: 0.85 at k = 3 (21 %) is the worst.
  const auto worst = numbers_in(lines[find_line(lines, "worst mesh quality")]);
  ASSERT_EQ(worst.size(), 2u);
  EXPECT_NEAR(worst[0], 0.85, 1e-9);
  EXPECT_NEAR(worst[1], 21.0, 1e-9);
  EXPECT_EQ(numbers_in(lines[find_line(lines, "meshes stored")]), std::vector<double>{3});
}

TEST(FemSummaryTest, KinematicCapsuleHasNoLoadAndNoMeshes) {
  const auto dir = scratch_dir("summary_kinematic");
  write_run(dir / "run.h5", SyntheticRun{});
  write_summary(dir / "run.h5", dir / "summary.txt");
  const auto lines = lines_of(dir / "summary.txt");
  EXPECT_TRUE(lines[find_line(lines, "peak die load")].ends_with("-"));
  EXPECT_EQ(numbers_in(lines[find_line(lines, "remeshes")]), std::vector<double>{0});
  EXPECT_EQ(numbers_in(lines[find_line(lines, "worst mesh quality")]), (std::vector<double>{1, 0}));
  EXPECT_EQ(numbers_in(lines[find_line(lines, "meshes stored")]), std::vector<double>{0});
}

TEST(FemSummaryTest, NoCapsuleSectionForABillet) {
  const auto dir = scratch_dir("summary_billet_fem");
  SyntheticRun run;
  run.billet = true;
  write_run(dir / "run.h5", run);
  write_summary(dir / "run.h5", dir / "summary.txt");
  for (const auto& l : lines_of(dir / "summary.txt")) {
    EXPECT_EQ(l.find("Capsule FEM"), std::string::npos) << l;
  }
}

}  // namespace
}  // namespace mushy::results::testing

namespace mushy::results::testing {
namespace {

TEST(CouplingSummaryTest, IterationsNonConvergedIncrementsAndTheLargestFinalResiduals) {
  const auto dir = scratch_dir("coupling_summary");
  SyntheticRun run;
  run.coupling = true;
  run.not_converged = {4, 5};
  write_run(dir / "run.h5", run);
  write_summary(dir / "run.h5", dir / "summary.txt");
  const auto lines = lines_of(dir / "summary.txt");
  const size_t i = find_line(lines, "Coupling (two-way-implicit: 5 coupled increments)");
  ASSERT_LT(i + 4, lines.size());
  // Iterates 1 + k % 3 at k = 1, 2, 4, 5, 6 (3 uncoupled): 2 + 3 + 2 + 3 + 1 = 11, the first
  // maximum at increment 2.
  EXPECT_EQ(numbers_in(lines[i + 1]), (std::vector<double>{11, 2.2, 3, 2})) << lines[i + 1];
  EXPECT_NE(lines[i + 2].find("not converged            2 increments: 4, 5"), std::string::npos)
      << lines[i + 2];
  // Final residual 1e-2 k / 10^(n-1): largest 0.06 at 6; change 1e-3 k / n: 2e-3 at 4.
  EXPECT_EQ(numbers_in(lines[i + 3]), (std::vector<double>{0.06, 6})) << lines[i + 3];
  EXPECT_EQ(numbers_in(lines[i + 4]), (std::vector<double>{0.002, 4})) << lines[i + 4];
}

TEST(CouplingSummaryTest, NoCouplingBlockWithoutRecords) {
  const auto dir = scratch_dir("uncoupled_summary");
  write_run(dir / "run.h5", SyntheticRun{});
  write_summary(dir / "run.h5", dir / "summary.txt");
  for (const auto& l : lines_of(dir / "summary.txt")) EXPECT_FALSE(l.starts_with("Coupling"));
}

}  // namespace
}  // namespace mushy::results::testing
