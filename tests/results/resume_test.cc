// Resuming an interrupted run: a file cut back with ResultsWriter::reopen and continued ends with
// exactly the content of the file of a run never interrupted (every dataset and attribute, timings
// and timestamps aside); read_resume_point; the coupling records (/coupling and the coupling_*
// series); the refusals.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <sstream>

#include "orchestrator/results/results_writer.h"
#include "orchestrator/results/xdmf.h"
#include "tests/results/h5_dump.h"
#include "tests/results/h5_read.h"
#include "tests/results/synthetic_run.h"

namespace mushy::results::testing {
namespace {

using Dims = std::vector<hsize_t>;

// What may differ between an interrupted and an uninterrupted run: wall-clock timings and the
// creation time.
bool ignored(const std::string& key) {
  return key.starts_with("/metrics/wall_") || key.starts_with("/metrics/dem_time_") ||
         key == "/@created";
}

// Every entry that differs, is missing in one file, or is extra, as readable lines.
std::vector<std::string> differences(const std::filesystem::path& a,
                                     const std::filesystem::path& b) {
  const H5Dump da = dump_file(a.string()), db = dump_file(b.string());
  std::vector<std::string> out;
  for (const auto& [key, value] : da) {
    if (ignored(key)) continue;
    const auto it = db.find(key);
    if (it == db.end()) {
      out.push_back(key + " only in the first file");
    } else if (it->second != value) {
      out.push_back(key + " differs:\n  " + value + "\n  " + it->second);
    }
  }
  for (const auto& [key, value] : db) {
    if (!ignored(key) && da.count(key) == 0) out.push_back(key + " only in the second file");
  }
  return out;
}

std::string text_of(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct Variant {
  const char* name;
  SyntheticRun run;
};

SyntheticRun coupled(int width) {
  SyntheticRun s;
  s.coupling = true;
  s.coupling_width = width;
  s.distribution_from_start = false;  // /distribution created at increment 2, back-filled
  return s;
}
SyntheticRun mesh_run() {
  SyntheticRun s = coupled(kNodes);
  s.fem_mesh = true;
  return s;
}
SyntheticRun billet_run() {
  SyntheticRun s;
  s.billet = true;
  s.liquid_from = 2;
  return s;
}

std::vector<Variant> variants() {
  return {{"one_way", SyntheticRun{}},
          {"coupled_mean", coupled(1)},
          {"coupled_per_segment_with_meshes", mesh_run()},
          {"billet", billet_run()}};
}

// One variant, resumed after keep_through.
struct ResumeCase {
  size_t variant;
  int keep_through;
};

std::string case_name(const ::testing::TestParamInfo<ResumeCase>& info) {
  return std::string(variants()[info.param.variant].name) + "_after_" +
         std::to_string(info.param.keep_through);
}

class ResumeTest : public ::testing::TestWithParam<ResumeCase> {
 protected:
  void SetUp() override {
    run_ = variants()[GetParam().variant].run;
    keep_ = GetParam().keep_through;
    dir_ = scratch_dir("resume_" + case_name({GetParam(), 0}));
    std::filesystem::create_directories(dir_ / "whole");
    std::filesystem::create_directories(dir_ / "resumed");
    whole_ = dir_ / "whole" / "results.h5";
    resumed_ = dir_ / "resumed" / "results.h5";
    write_run(whole_, run_);
  }
  void finish_resumed() {
    ResultsWriter w = ResultsWriter::reopen(resumed_, static_cast<uint32_t>(keep_));
    write_increments(w, run_, keep_ + 1, run_.increments);
    w.set_status("completed");
  }
  SyntheticRun run_;
  int keep_ = 0;
  std::filesystem::path dir_, whole_, resumed_;
};

TEST_P(ResumeTest, StoppedOneIncrementLaterAndResumedTheFileIsThatOfTheWholeRun) {
  write_run(resumed_, run_, keep_ + 1, /*complete=*/false);  // results flushed to k + 1
  const ResumePoint p = read_resume_point(resumed_);
  EXPECT_EQ(p.completed, static_cast<uint32_t>(keep_ + 1));
  EXPECT_EQ(p.status, "running");
  finish_resumed();
  const auto diff = differences(whole_, resumed_);
  EXPECT_TRUE(diff.empty()) << diff.size() << " differences, the first:\n"
                            << (diff.empty() ? "" : diff.front());
  // The sidecar, regenerated from the file, is that of the whole run too.
  write_xdmf(whole_, dir_ / "whole" / "results.xdmf");
  write_xdmf(resumed_, dir_ / "resumed" / "results.xdmf");
  EXPECT_EQ(text_of(dir_ / "whole" / "results.xdmf"), text_of(dir_ / "resumed" / "results.xdmf"));
}

// The same for fewer cases: a killed process, and a resume where the file ends.
class KilledRunTest : public ResumeTest {};
class ResumeAtTheEndTest : public ResumeTest {};

TEST_P(KilledRunTest, AProcessKilledWithoutClosingTheFileIsResumedToTheSameFile) {
  // The child writes up to k + 1 (the frame of k + 1 included) and dies without a destructor.
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    RunInfo info = run_info();
    if (run_.fem_mesh) info.fem_backend = "dealii";
    if (run_.billet) {
      info.mode = "none";
      info.fem_backend = "none";
      info.dem_backend = "disc-2d";
    }
    if (run_.coupling) info.mode = "two-way-implicit";
    auto* w = new ResultsWriter(resumed_, info);
    w->write_setup(fem_setup(run_), dem_setup(run_));
    write_increments(*w, run_, 1, keep_ + 1);
    _exit(0);
  }
  int wstatus = 0;
  ASSERT_EQ(waitpid(pid, &wstatus, 0), pid);
  ASSERT_TRUE(WIFEXITED(wstatus) && WEXITSTATUS(wstatus) == 0);
  finish_resumed();
  const auto diff = differences(whole_, resumed_);
  EXPECT_TRUE(diff.empty()) << diff.size() << " differences, the first:\n"
                            << (diff.empty() ? "" : diff.front());
}

TEST_P(ResumeAtTheEndTest, ResumingWhereTheFileEndsRemovesNothing) {
  write_run(resumed_, run_, keep_, /*complete=*/false);
  finish_resumed();
  EXPECT_TRUE(differences(whole_, resumed_).empty());
}

std::vector<ResumeCase> resume_cases() {  // every k for every variant
  std::vector<ResumeCase> cases;
  for (size_t v = 0; v < variants().size(); ++v) {
    // 0: setup only (the crop, frames after 0 and coupling go); 1 and 2 straddle the creation of
    // /distribution (coupled runs) and of the liquid series (billet); 3 is uncoupled and has a
    // frame; 4 has a remesh and is not converged; 5 the last before the end.
    for (int k = 0; k <= 5; ++k) cases.push_back({v, k});
  }
  return cases;
}

std::vector<ResumeCase> some_cases(std::initializer_list<int> ks) {
  std::vector<ResumeCase> cases;
  for (size_t v = 0; v < variants().size(); ++v) {
    for (int k : ks) cases.push_back({v, k});
  }
  return cases;
}

INSTANTIATE_TEST_SUITE_P(Runs, ResumeTest, ::testing::ValuesIn(resume_cases()), case_name);
INSTANTIATE_TEST_SUITE_P(Runs, KilledRunTest, ::testing::ValuesIn(some_cases({0, 2, 4})),
                         case_name);
INSTANTIATE_TEST_SUITE_P(Runs, ResumeAtTheEndTest, ::testing::ValuesIn(some_cases({0, 5})),
                         case_name);

TEST(H5DumpTest, TheComparisonSeesOneChangedValueAndIgnoresOnlyTimings) {
  const auto dir = scratch_dir("dump_comparison");
  const auto a = dir / "a.h5", b = dir / "b.h5";
  write_run(a, SyntheticRun{});
  write_run(b, SyntheticRun{});
  ASSERT_TRUE(differences(a, b).empty());
  hid_t f = H5Fopen(b.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  for (const char* path : {"/metrics/wall_dem", "/metrics/alignment", "/metrics/dem_time_total"}) {
    hid_t d = H5Dopen2(f, path, H5P_DEFAULT);
    std::vector<double> v(7);
    H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    v[3] = std::nextafter(v[3], 2.0);
    H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, v.data());
    H5Dclose(d);
  }
  H5Fclose(f);
  const auto diff = differences(a, b);
  ASSERT_EQ(diff.size(), 1u);
  EXPECT_TRUE(diff[0].starts_with("/metrics/alignment differs")) << diff[0];
}

class ResumePointTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    h5_ = dir_ / "results.h5";
  }
  std::filesystem::path dir_, h5_;
  SyntheticRun run_ = coupled(3);
};

TEST_F(ResumePointTest, TellsTheRunTheLastCompleteIncrementAndThePressuresTheFemTook) {
  write_run(h5_, run_, /*last=*/5, /*complete=*/false);
  const ResumePoint p = read_resume_point(h5_);
  const RunInfo expected = run_info();
  EXPECT_EQ(p.info.run_name, expected.run_name);
  EXPECT_EQ(p.info.mode, "two-way-implicit");
  EXPECT_EQ(p.info.fem_backend, expected.fem_backend);
  EXPECT_EQ(p.info.dem_backend, expected.dem_backend);
  EXPECT_EQ(p.info.case_text, expected.case_text);
  EXPECT_EQ(p.info.resolved_case, expected.resolved_case);
  EXPECT_EQ(p.info.overrides, expected.overrides);
  EXPECT_EQ(p.info.seed, expected.seed);
  EXPECT_EQ(p.info.software_version, expected.software_version);
  EXPECT_EQ(p.status, "running");
  EXPECT_EQ(p.completed, 5u);
  ASSERT_EQ(p.pressures.size(), 5u);
  for (int k = 1; k <= 5; ++k) {
    if (k == 3) {
      EXPECT_TRUE(p.pressures[k - 1].empty()) << "increment 3 is uncoupled";
      continue;
    }
    ASSERT_EQ(p.pressures[k - 1].size(), 3u) << k;
    for (int j = 0; j < 3; ++j) EXPECT_EQ(p.pressures[k - 1][j], coupling_pressure(k, j));
  }
}

TEST_F(ResumePointTest, ACompletedRunAndASetupOnlyRun) {
  write_run(h5_, run_);
  ResumePoint p = read_resume_point(h5_);
  EXPECT_EQ(p.status, "completed");
  EXPECT_EQ(p.completed, 6u);
  EXPECT_EQ(p.pressures.size(), 6u);
  write_run(h5_, run_, /*last=*/0, /*complete=*/false);
  p = read_resume_point(h5_);
  EXPECT_EQ(p.completed, 0u);
  EXPECT_TRUE(p.pressures.empty());
}

TEST_F(ResumePointTest, AFrameTheRunDiedWritingIsNotComplete) {
  write_run(h5_, run_, /*last=*/3, /*complete=*/false);  // frame_0001 is increment 3's
  {
    H5File check(h5_.string());
    ASSERT_EQ(number_attr(check.id(), "/frames/frame_0001", "increment"), 3.0);
  }
  // Cut the frame short as a crash in write_frame would: its last attribute never written.
  hid_t f = H5Fopen(h5_.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  ASSERT_GE(H5Adelete_by_name(f, "/frames/frame_0001", "lower_die", H5P_DEFAULT), 0);
  H5Fclose(f);
  EXPECT_EQ(read_resume_point(h5_).completed, 2u);
  EXPECT_THROW(ResultsWriter::reopen(h5_, 3), std::runtime_error);
  {
    ResultsWriter w = ResultsWriter::reopen(h5_, 2);  // the broken frame goes
    write_increments(w, run_, 3, run_.increments);
    w.set_status("completed");
  }
  const auto whole = dir_ / "whole.h5";
  write_run(whole, run_);
  EXPECT_TRUE(differences(whole, h5_).empty());
}

TEST_F(ResumePointTest, TheReopenedWriterKeepsRefusingWhatTheFirstWouldHave) {
  write_run(h5_, run_, /*last=*/4, /*complete=*/false);
  ResultsWriter w = ResultsWriter::reopen(h5_, 2);
  EXPECT_EQ(read_resume_point(h5_).status, "running");
  // Increments must follow 2; frames must follow the last kept one (none kept after 0).
  EXPECT_THROW(w.append_increment(interface(run_, 2), report(run_, 2), times(2)),
               std::invalid_argument);
  EXPECT_THROW(w.write_frame(frame(run_, 0), interface(run_, 0), 0.0), std::invalid_argument);
  // The pressure keeps the width of the first record.
  CouplingRecord r = *coupling_record(run_, 4);  // 3 is uncoupled: borrow 4's
  r.pressure.push_back(1.0);
  EXPECT_THROW(w.append_increment(interface(run_, 3), report(run_, 3), times(3), &r),
               std::invalid_argument);
  EXPECT_NO_THROW(w.append_increment(interface(run_, 3), report(run_, 3), times(3)));
}

TEST_F(ResumePointTest, NotAResultsFileOrResumingPastTheEndIsRefusedNamingTheFile) {
  auto message = [](const std::function<void()>& f) {
    try {
      f();
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("no std::runtime_error");
  };
  const auto missing = dir_ / "missing.h5";
  EXPECT_NE(message([&] { read_resume_point(missing); }).find("missing.h5"), std::string::npos);
  EXPECT_NE(message([&] { ResultsWriter::reopen(missing, 0); }).find("does not exist"),
            std::string::npos);

  const auto text = dir_ / "case.toml";
  std::ofstream(text) << "[run]\nname = \"x\"\n";
  const std::string not_hdf5 = message([&] { ResultsWriter::reopen(text, 0); });
  EXPECT_NE(not_hdf5.find("case.toml"), std::string::npos) << not_hdf5;
  EXPECT_NE(not_hdf5.find("not an HDF5 file"), std::string::npos) << not_hdf5;
  EXPECT_NE(message([&] { read_resume_point(text); }).find("case.toml"), std::string::npos);

  const auto other = dir_ / "other.h5";
  H5Fclose(H5Fcreate(other.c_str(), H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT));
  const std::string foreign = message([&] { ResultsWriter::reopen(other, 0); });
  EXPECT_NE(foreign.find("other.h5 is not a mushy results file"), std::string::npos) << foreign;
  EXPECT_NE(message([&] { read_resume_point(other); }).find("not a mushy results file"),
            std::string::npos);

  { ResultsWriter w(dir_ / "no_setup.h5", run_info()); }
  EXPECT_NE(message([&] { ResultsWriter::reopen(dir_ / "no_setup.h5", 0); }).find("no setup"),
            std::string::npos);

  write_run(h5_, run_, /*last=*/3, /*complete=*/false);
  const std::string past = message([&] { ResultsWriter::reopen(h5_, 4); });
  EXPECT_NE(past.find("results.h5"), std::string::npos) << past;
  EXPECT_NE(past.find("complete only up to 3"), std::string::npos) << past;
  // A refused reopen leaves the file as it was.
  EXPECT_EQ(read_resume_point(h5_).completed, 3u);
}

class CouplingWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    h5_ = (dir_ / "results.h5").string();
  }
  std::filesystem::path dir_;
  std::string h5_;
  SyntheticRun run_ = coupled(kNodes);
};

TEST_F(CouplingWriterTest, PressureRowsPerCoupledIncrementAndTheHistoryOfEveryIterate) {
  write_run(h5_, run_);
  H5File f(h5_);
  const std::vector<int> coupled_increments = {1, 2, 4, 5, 6};  // 3 is uncoupled
  const size_t rows = coupled_increments.size();
  ASSERT_EQ(dims_of(f.id(), "/coupling/pressure"), (Dims{rows, kNodes}));
  EXPECT_EQ(string_attr(f.id(), "/coupling/pressure", "unit"), "Pa");
  EXPECT_EQ(type_class(f.id(), "/coupling/increment"), H5T_INTEGER);
  const auto inc = read_all(f.id(), "/coupling/increment");
  const auto p = read_all(f.id(), "/coupling/pressure");
  size_t iterates = 0;
  for (size_t i = 0; i < rows; ++i) {
    const int k = coupled_increments[i];
    EXPECT_EQ(inc.at(i), k);
    for (int j = 0; j < kNodes; ++j) EXPECT_EQ(p.at(i * kNodes + j), coupling_pressure(k, j));
    iterates += coupling_iterations(k);
  }
  ASSERT_EQ(dims_of(f.id(), "/coupling/history"), (Dims{iterates, 5}));
  const auto h = read_all(f.id(), "/coupling/history");
  size_t row = 0;
  for (int k : coupled_increments) {
    for (int i = 1; i <= static_cast<int>(coupling_iterations(k)); ++i, ++row) {
      EXPECT_EQ(h[5 * row], k);
      EXPECT_EQ(h[5 * row + 1], i);
      EXPECT_EQ(h[5 * row + 2], coupling_residual(k, i));
      if (i == 1) {
        EXPECT_TRUE(std::isnan(h[5 * row + 3])) << "nothing to compare the first iterate with";
      } else {
        EXPECT_EQ(h[5 * row + 3], coupling_change(k, i));
      }
      EXPECT_EQ(h[5 * row + 4], coupling_difference(k, i));
    }
  }
}

TEST_F(CouplingWriterTest, MetricColumnsHoldTheFinalValuesAndNaNWithoutARecord) {
  write_run(h5_, run_);
  H5File f(h5_);
  const auto it = read_all(f.id(), "/metrics/coupling_iterations");
  const auto res = read_all(f.id(), "/metrics/coupling_pressure_residual");
  const auto change = read_all(f.id(), "/metrics/coupling_displacement_change");
  const auto conv = read_all(f.id(), "/metrics/coupling_converged");
  const auto p = read_all(f.id(), "/metrics/coupling_pressure");
  EXPECT_EQ(string_attr(f.id(), "/metrics/coupling_pressure", "unit"), "Pa");
  ASSERT_EQ(it.size(), 7u);
  for (int k : {0, 3}) {  // the packed state and the uncoupled increment
    for (const auto* v : {&it, &res, &change, &conv, &p}) EXPECT_TRUE(std::isnan(v->at(k))) << k;
  }
  for (int k : {1, 2, 4, 5, 6}) {
    const int n = static_cast<int>(coupling_iterations(k));
    EXPECT_EQ(it[k], n);
    EXPECT_EQ(res[k], coupling_residual(k, n));
    if (n > 1) {
      EXPECT_EQ(change[k], coupling_change(k, n));
    }
    EXPECT_EQ(conv[k], k == 4 ? 0.0 : 1.0);
    double mean = 0;
    for (int j = 0; j < kNodes; ++j) mean += coupling_pressure(k, j) / kNodes;
    EXPECT_NEAR(p[k], mean, 1e-9 * mean);
  }
}

TEST_F(CouplingWriterTest, WithoutRecordsTheColumnsAreNaNAndThereIsNoCouplingGroup) {
  write_run(h5_, SyntheticRun{});
  H5File f(h5_);
  EXPECT_FALSE(link_exists(f.id(), "/coupling"));
  for (const char* name :
       {"coupling_iterations", "coupling_pressure_residual", "coupling_displacement_change",
        "coupling_converged", "coupling_pressure"}) {
    const auto v = read_all(f.id(), std::string("/metrics/") + name);
    ASSERT_EQ(v.size(), 7u) << name;
    for (double x : v) EXPECT_TRUE(std::isnan(x)) << name;
  }
}

TEST_F(CouplingWriterTest, BadRecordsAreRefusedWithAMessageAndNothingWritten) {
  ResultsWriter w(h5_, run_info());
  w.write_setup(fem_setup(run_), dem_setup(run_));
  write_increments(w, run_, 1, 1);
  auto refused = [&](CouplingRecord r, const std::string& fragment) {
    try {
      w.append_increment(interface(run_, 2), report(run_, 2), times(2), &r);
      ADD_FAILURE() << "accepted; expected a message with \"" << fragment << "\"";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
    }
  };
  const CouplingRecord good = *coupling_record(run_, 2);
  CouplingRecord r = good;
  r.pressure.pop_back();
  refused(r, "the run's first record had 8");
  r = good;
  r.pressure.clear();
  refused(r, "has no pressure");
  r = good;
  r.iterations = 0;
  r.history.clear();
  refused(r, "0 iterations");
  r = good;
  r.history.pop_back();
  refused(r, "expected one per iterate");
  // Nothing of increment 2 was written; a good record still goes in as increment 2.
  r = good;
  r.history.clear();  // a record without its history stores no history row
  EXPECT_NO_THROW(w.append_increment(interface(run_, 2), report(run_, 2), times(2), &r));
  w.set_status("completed");
  H5File f(h5_);
  EXPECT_EQ(dims_of(f.id(), "/metrics/increment"), Dims{3});
  EXPECT_EQ(dims_of(f.id(), "/coupling/pressure"), (Dims{2, kNodes}));
  EXPECT_EQ(dims_of(f.id(), "/coupling/history"), (Dims{coupling_iterations(1), 5}));
}

}  // namespace
}  // namespace mushy::results::testing
