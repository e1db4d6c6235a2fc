#pragma once
// What the results-writer tests share: a writer on a scratch file of a synthetic run, and a
// check that a call is refused with a message.
#include <gtest/gtest.h>

#include <exception>
#include <filesystem>
#include <string>
#include <vector>

#include "tests/results/h5_read.h"
#include "tests/results/synthetic_run.h"

namespace mushy::results::testing {

using Dims = std::vector<hsize_t>;

class ResultsWriterTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = scratch_dir(::testing::UnitTest::GetInstance()->current_test_info()->name());
    h5_ = (dir_ / "run.h5").string();
  }
  std::filesystem::path dir_;
  std::string h5_;
  SyntheticRun run_;
};

// Runs f and expects std::exception whose message contains `needle`.
template <typename F>
inline void expect_error(F f, const std::string& needle) {
  try {
    f();
    ADD_FAILURE() << "no exception; expected one mentioning \"" << needle << "\"";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
  }
}

}  // namespace mushy::results::testing
