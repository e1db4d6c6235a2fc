// The quasi-static watch end to end (time.max_inertial_number, time.on_inertial_excess) on the
// small capsule: the limits are set from the inertial numbers the same case measured without a
// limit (the runs are deterministic), below them to trip the watch, far above to pass it.
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "run_command.h"
#include "tests/results/h5_read.h"

namespace mushy::e2e {
namespace {

using results::testing::H5File;
using results::testing::read_all;
using results::testing::string_attr;

const std::string kSmall = (kSource / "cases/tests/small_capsule.toml").string();

std::string small_run(const std::filesystem::path& dir, const std::string& extra = "") {
  return "run " + kSmall + " --set run.output_dir=" + dir.string() + extra;
}

std::string limit(double v, const char* on_excess) {
  char b[128];
  std::snprintf(b, sizeof b,
                " --set time.max_inertial_number=%.17g --set time.on_inertial_excess=%s", v,
                on_excess);
  return b;
}

std::size_t count(const std::string& s, const std::string& part) {
  std::size_t n = 0;
  for (auto at = s.find(part); at != std::string::npos; at = s.find(part, at + 1)) ++n;
  return n;
}

// Row 0 (the packing) has no inertial number (NaN): the increments' rows, bit for bit.
void expect_same_increments(const std::vector<double>& a, const std::vector<double>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 1; k < a.size(); ++k) EXPECT_EQ(a[k], b[k]) << "increment " << k;
}

std::string read_text(const std::filesystem::path& p) {
  std::ifstream in(p);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The case without a limit: its inertial number per increment (row 0, the packing, has none).
class QuasiStatic : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // One folder per process: ctest runs each test of the suite in a process of its own, at
    // the same time, and each sets the suite up.
    const auto dir = scratch("quasi_reference_" + std::to_string(::getpid()));
    reference_ = new Outcome(run(small_run(dir, " --set output.progress=true")));
    H5File h5((dir / "small_capsule/results.h5").string());
    inertial_ = read_all(h5.id(), "/metrics/inertial_number");
    summary_ = read_text(dir / "small_capsule/summary.txt");
  }
  static void TearDownTestSuite() { delete reference_; }

  // The largest inertial number over the increments and where; the smallest.
  static std::size_t argmax() {
    return static_cast<std::size_t>(std::max_element(inertial_.begin() + 1, inertial_.end()) -
                                    inertial_.begin());
  }
  static double smallest() { return *std::min_element(inertial_.begin() + 1, inertial_.end()); }

  static inline Outcome* reference_ = nullptr;
  static inline std::vector<double> inertial_;
  static inline std::string summary_;
};

TEST_F(QuasiStatic, WithoutALimitTheRunShowsItsInertialNumberAndSaysWhetherItStayedQuasiStatic) {
  ASSERT_EQ(reference_->status, 0) << reference_->output;
  ASSERT_EQ(inertial_.size(), 5u);  // the packing and 4 increments
  for (std::size_t k = 1; k < inertial_.size(); ++k)
    EXPECT_TRUE(std::isfinite(inertial_[k]) && inertial_[k] > 0) << "increment " << k;
  std::printf("small_capsule inertial number per increment:");
  for (std::size_t k = 1; k < inertial_.size(); ++k) std::printf(" %.4g", inertial_[k]);
  std::printf("\n");
  const std::string& out = reference_->output;
  EXPECT_EQ(out.find("warning"), std::string::npos) << out;
  // The progress line carries I and the energy ratio; the run ends with the watch's line.
  EXPECT_NE(out.find("  I "), std::string::npos) << out;
  EXPECT_NE(out.find("Ek/Ee "), std::string::npos) << out;
  char largest[64];
  std::snprintf(largest, sizeof largest, "largest %.3g at increment %zu", inertial_[argmax()],
                argmax());
  EXPECT_NE(out.find("quasi-static watch: inertial number I"), std::string::npos) << out;
  EXPECT_NE(out.find(largest), std::string::npos) << largest << " in:\n" << out;
  const bool quasi = inertial_[argmax()] <= 1e-3;
  const char* verdict = quasi ? "the run stayed quasi-static" : "the run did NOT stay quasi-static";
  EXPECT_NE(out.find(verdict), std::string::npos) << out;
  // summary.txt: the same values and verdict, read from results.h5.
  EXPECT_NE(summary_.find("Quasi-static watch"), std::string::npos) << summary_;
  EXPECT_NE(summary_.find(largest), std::string::npos) << largest << " in:\n" << summary_;
  EXPECT_NE(summary_.find(verdict), std::string::npos) << summary_;
}

// "error": the run stops at the first increment above the limit, that increment recorded, the
// file's status saying why, naming the key and the knob.
TEST_F(QuasiStatic, ErrorStopsAtTheFirstExcessAndKeepsWhatWasComputed) {
  ASSERT_EQ(inertial_.size(), 5u);
  const std::size_t k = argmax();
  const double below = inertial_[k] * (1 - 1e-9);
  // The first increment above `below` is argmax (ties: the first of them).
  const auto dir = scratch("quasi_error");
  const Outcome o = run(small_run(dir, limit(below, "error")));
  ASSERT_EQ(o.status, 1) << o.output;
  const std::string at = "increment " + std::to_string(k);
  for (const std::string& part : {at, std::string("time.max_inertial_number"),
                                  std::string("time.mass_scaling"), std::string("results.h5")})
    EXPECT_NE(o.output.find(part), std::string::npos) << part << " in:\n" << o.output;
  const auto run_dir = dir / "small_capsule";
  H5File h5((run_dir / "results.h5").string());
  const std::string status = string_attr(h5.id(), "/", "status");
  EXPECT_EQ(status.rfind("failed: ", 0), 0u) << status;
  EXPECT_NE(status.find("time.max_inertial_number"), std::string::npos) << status;
  EXPECT_NE(status.find(at), std::string::npos) << status;
  // Increments 1..k are on disk, bit for bit the unlimited run's.
  const auto kept = read_all(h5.id(), "/metrics/inertial_number");
  ASSERT_EQ(kept.size(), k + 1);
  for (std::size_t j = 1; j <= k; ++j) EXPECT_EQ(kept[j], inertial_[j]) << "increment " << j;
  EXPECT_TRUE(std::filesystem::exists(run_dir / "summary.txt"));
  EXPECT_NE(read_text(run_dir / "summary.txt").find("status           failed"), std::string::npos);
}

// "warn" below every increment's value: the run completes and warns once, at increment 1, even
// with output.progress = false (the case's).
TEST_F(QuasiStatic, WarnGoesOnAndWarnsOnce) {
  ASSERT_EQ(inertial_.size(), 5u);
  const auto dir = scratch("quasi_warn");
  const Outcome o = run(small_run(dir, limit(0.5 * smallest(), "warn")));
  ASSERT_EQ(o.status, 0) << o.output;
  EXPECT_EQ(count(o.output, "warning: the inertial number"), 1u) << o.output;
  EXPECT_NE(o.output.find("at increment 1 exceeds time.max_inertial_number"), std::string::npos)
      << o.output;
  EXPECT_NE(o.output.find("time.mass_scaling"), std::string::npos) << o.output;
  H5File h5((dir / "small_capsule/results.h5").string());
  EXPECT_EQ(string_attr(h5.id(), "/", "status"), "completed");
  expect_same_increments(read_all(h5.id(), "/metrics/inertial_number"), inertial_);
}

// A limit far above passes silently, with either action.
TEST_F(QuasiStatic, AFarLimitPassesSilently) {
  ASSERT_EQ(inertial_.size(), 5u);
  for (const char* on_excess : {"warn", "error"}) {
    SCOPED_TRACE(on_excess);
    const auto dir = scratch(std::string("quasi_far_") + on_excess);
    const Outcome o = run(small_run(dir, limit(1e3 * inertial_[argmax()], on_excess)));
    ASSERT_EQ(o.status, 0) << o.output;
    EXPECT_EQ(o.output.find("inertial"), std::string::npos) << o.output;
    H5File h5((dir / "small_capsule/results.h5").string());
    EXPECT_EQ(string_attr(h5.id(), "/", "status"), "completed");
    expect_same_increments(read_all(h5.id(), "/metrics/inertial_number"), inertial_);
  }
}

}  // namespace
}  // namespace mushy::e2e
