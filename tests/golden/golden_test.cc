// Golden regression: the shipped cases (shortened) give bit-identical results data to the
// stored goldens. A change that is meant to alter results regenerates them deliberately:
//
//   MUSHY_REGENERATE_GOLDENS=1 build/bin/golden_test    (then review `git diff tests/golden`)
//
// Compared: every dataset under /metrics, /frames, /distribution, /interface and /coupling,
// except wall-clock timings (metrics named wall_* and dem_time_* but not dem_time, the DEM's
// physical clock). Values are stored as hexadecimal floats, so a golden is exact and diffable.
// The goldens hold for this project's build on its machine kind (Debian 12, g++ 12, x86-64);
// another compiler or libm may move the last bits: regenerate there and compare with tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <ostream>
#include <sstream>

#include "tests/e2e/run_command.h"
#include "tests/golden/golden_runs.h"
#include "tests/results/h5_read.h"

namespace mushy::golden {
namespace {

using Data = std::map<std::string, std::vector<double>>;  // dataset path -> values
using results::testing::H5File;

bool is_timing(const std::string& path) {
  const auto slash = path.find_last_of('/');
  const std::string name = path.substr(slash + 1);
  return name.starts_with("wall_") || name.starts_with("dem_time_") || name.ends_with("_time") ||
         name == "timings";
}

herr_t collect(hid_t, const char* name, const H5O_info_t* info, void* out) {
  if (info->type == H5O_TYPE_DATASET) static_cast<std::vector<std::string>*>(out)->push_back(name);
  return 0;
}

// Every numeric dataset of the compared groups.
Data read_results(const std::filesystem::path& h5) {
  H5File f(h5.string());
  Data data;
  for (const std::string group :
       {"/metrics", "/frames", "/distribution", "/interface", "/coupling"}) {
    if (!results::testing::link_exists(f.id(), group)) continue;
    std::vector<std::string> names;
    const hid_t g = H5Gopen2(f.id(), group.c_str(), H5P_DEFAULT);
    H5Ovisit2(g, H5_INDEX_NAME, H5_ITER_INC, collect, &names, H5O_INFO_BASIC);
    H5Gclose(g);
    for (const auto& n : names) {
      const std::string path = group + "/" + n;
      const H5T_class_t c = results::testing::type_class(f.id(), path);
      if (c != H5T_FLOAT && c != H5T_INTEGER) continue;
      if (group == "/metrics" && is_timing(path)) continue;
      data[path] = results::testing::read_all(f.id(), path);
    }
  }
  return data;
}

std::filesystem::path golden_path(const std::string& name) {
  return e2e::kSource / "tests/golden/data" / (name + ".golden");
}

void write_golden(const std::filesystem::path& file, const GoldenRun& r, const Data& data) {
  std::ofstream out(file);
  out << "# mushy golden: " << r.case_file << r.overrides << "\n";
  char buf[40];
  for (const auto& [path, values] : data) {
    out << path << ' ' << values.size();
    for (double v : values) {
      std::snprintf(buf, sizeof buf, " %a", v);
      out << buf;
    }
    out << '\n';
  }
}

Data read_golden(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::runtime_error(file.string() + " is missing: regenerate the goldens");
  Data data;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream s(line);
    std::string path, word;
    std::size_t n = 0;
    s >> path >> n;
    std::vector<double> v;
    v.reserve(n);
    while (s >> word) v.push_back(std::strtod(word.c_str(), nullptr));
    if (v.size() != n) throw std::runtime_error(file.string() + ": bad line for " + path);
    data[path] = std::move(v);
  }
  return data;
}

bool same(double a, double b) {
  return a == b || (std::isnan(a) && std::isnan(b));
}

class Golden : public ::testing::TestWithParam<GoldenRun> {};

}  // namespace

// gtest names a run by its golden file, not by its bytes.
void PrintTo(const GoldenRun& r, std::ostream* os) {
  *os << r.name;
}

namespace {

// Runs r (env prefixed to the command line) and compares its results bit for bit with its
// golden, or rewrites the golden with MUSHY_REGENERATE_GOLDENS set.
void check_against_golden(const GoldenRun& r, const std::string& env = "") {
  const auto dir = e2e::scratch("golden_" + r.name);
  const e2e::Outcome o =
      e2e::run("run " + (e2e::kSource / r.case_file).string() +
                   " --set run.output_dir=" + dir.string() + " --set run.name=run" + r.overrides,
               env);
  ASSERT_EQ(o.status, 0) << o.output;
  const Data now = read_results(dir / "run/results.h5");
  ASSERT_FALSE(now.empty());
  if (std::getenv("MUSHY_REGENERATE_GOLDENS") != nullptr) {
    if (env.empty()) write_golden(golden_path(r.name), r, now);
    GTEST_SKIP() << "regenerated " << golden_path(r.name);
  }
  const Data expected = read_golden(golden_path(r.name));
  for (const auto& [path, values] : expected) {
    const auto it = now.find(path);
    if (it == now.end()) {
      ADD_FAILURE() << path << " is in the golden but not in the run";
      continue;
    }
    ASSERT_EQ(it->second.size(), values.size()) << path;
    for (std::size_t i = 0; i < values.size(); ++i)
      if (!same(it->second[i], values[i])) {
        ADD_FAILURE() << path << "[" << i << "] = " << it->second[i] << ", golden " << values[i]
                      << " (max |difference| over the dataset "
                      << results::testing::max_abs_difference(it->second, values) << ")";
        break;
      }
  }
  for (const auto& [path, values] : now)
    EXPECT_TRUE(expected.contains(path)) << path << " is new: regenerate the goldens";
}

TEST_P(Golden, ResultsAreBitIdentical) {
  check_against_golden(GetParam());
}

// Same case, same result, whatever the heap's layout: with glibc's per-thread cache off the
// services' blocks land elsewhere. The 3D liquid cells once chose which cell of a facet checks
// it by comparing the cells' addresses, and this run moved by rounding (~1e-16). (Under the
// address sanitizer, which has its own allocator, the setting has no effect.)
TEST(GoldenUnderAnotherHeap, TheBilletOfSpheresWithLiquidCellsGivesTheSameResults) {
  for (const GoldenRun& r : golden_runs())
    if (r.name == "billet_spheres_3d") {
      check_against_golden(r, "GLIBC_TUNABLES=glibc.malloc.tcache_count=0");
      return;
    }
  FAIL() << "no golden run named billet_spheres_3d";
}

INSTANTIATE_TEST_SUITE_P(ShippedCases, Golden, ::testing::ValuesIn(golden_runs()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace mushy::golden
