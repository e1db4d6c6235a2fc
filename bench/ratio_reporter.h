#pragma once
// A console reporter that also keeps one per-item counter of every run and, at the end,
// prints each benchmark's median against a baseline benchmark of the same binary run. The
// machine is shared and noisy, so comparisons are only made between numbers measured side by
// side in one process (best with repetitions and random interleaving, which the benchmark
// mains turn on by default).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <utility>
#include <vector>

namespace mushy::bench {

class RatioReporter : public benchmark::ConsoleReporter {
 public:
  // counter: name of a user counter holding a cost per item (e.g. seconds per evaluation).
  // baseline: the name of the benchmark a run is compared with ("" = none).
  // scale, unit: how the counter is printed (e.g. 1e9, "ns").
  RatioReporter(std::string counter, std::function<std::string(const std::string&)> baseline,
                double scale, std::string unit)
      : counter_(std::move(counter)),
        baseline_(std::move(baseline)),
        scale_(scale),
        unit_(std::move(unit)) {}
  // With explicit console options: OO_Tabular gives tables without colour codes, which read
  // the same piped into a file.
  RatioReporter(std::string counter, std::function<std::string(const std::string&)> baseline,
                double scale, std::string unit, OutputOptions options)
      : RatioReporter(std::move(counter), std::move(baseline), scale, std::move(unit)) {
    output_options_ = options;
  }

  void ReportRuns(const std::vector<Run>& reports) override {
    ConsoleReporter::ReportRuns(reports);
    for (const Run& r : reports) {
      if (r.error_occurred) continue;
      // Single runs; or, when only aggregates are reported, their median.
      const bool median = r.run_type == Run::RT_Aggregate && r.aggregate_name == "median";
      if (r.run_type != Run::RT_Iteration && !median) continue;
      const auto it = r.counters.find(counter_);
      if (it == r.counters.end()) continue;
      const std::string name = r.run_name.function_name;
      if (samples_.find(name) == samples_.end() && medians_.find(name) == medians_.end())
        order_.push_back({r.family_index, name});
      (median ? medians_ : samples_)[name].push_back(it->second.value);
      if (median) median_reps_[name] = static_cast<std::size_t>(r.repetitions);
    }
  }

  void Finalize() override {
    ConsoleReporter::Finalize();
    if (order_.empty()) return;
    std::printf("\nSummary: median '%s' per item over repetitions, and its ratio to the baseline\n",
                counter_.c_str());
    std::printf("%-44s %6s %12s %10s  %s\n", "benchmark", "reps", unit_.c_str(), "ratio",
                "baseline");
    std::sort(order_.begin(), order_.end());  // registration order, whatever the run order
    for (const auto& [family, name] : order_) {
      const auto [m, reps] = value(name);
      const std::string base = baseline_(name);
      const auto [b, base_reps] = value(base);
      if (base.empty() || base_reps == 0) {
        std::printf("%-44s %6zu %12.4g %10s\n", name.c_str(), reps, m * scale_, "-");
      } else {
        std::printf("%-44s %6zu %12.4g %10.3f  %s\n", name.c_str(), reps, m * scale_, m / b,
                    base.c_str());
      }
    }
    std::fflush(stdout);
  }

 private:
  // The median of a benchmark's runs and how many there were (0 = none).
  std::pair<double, std::size_t> value(const std::string& name) const {
    const auto s = samples_.find(name);
    if (s != samples_.end() && !s->second.empty()) return {median(s->second), s->second.size()};
    const auto m = medians_.find(name);
    if (m != medians_.end() && !m->second.empty())
      return {m->second.front(), median_reps_.at(name)};
    return {0.0, 0};
  }
  static double median(std::vector<double> v) {
    std::sort(v.begin(), v.end());
    const std::size_t n = v.size();
    return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
  }

  std::string counter_;
  std::function<std::string(const std::string&)> baseline_;
  double scale_;
  std::string unit_;
  std::map<std::string, std::vector<double>> samples_, medians_;
  std::map<std::string, std::size_t> median_reps_;
  std::vector<std::pair<std::int64_t, std::string>> order_;
};

// argv with defaults put first, so that flags given on the command line (parsed later) win.
inline std::vector<char*> with_default_flags(int argc, char** argv,
                                             std::vector<std::string>& defaults) {
  std::vector<char*> out{argv[0]};
  for (std::string& d : defaults) out.push_back(d.data());
  for (int k = 1; k < argc; ++k) out.push_back(argv[k]);
  out.push_back(nullptr);
  return out;
}

}  // namespace mushy::bench
