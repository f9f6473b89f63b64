// What the benchmark programs share: time-unit conversion and the min/median of repetitions,
// collected by their reporters to print kernel/baseline ratios measured in the same process.
#pragma once

#include <algorithm>
#include <string>
#include <vector>

#include <benchmark/benchmark.h>

namespace choreo::bench {

/// A benchmark time value in its unit, in seconds.
inline double ToSeconds(double value, benchmark::TimeUnit unit) {
  switch (unit) {
    case benchmark::kNanosecond:
      return value * 1e-9;
    case benchmark::kMicrosecond:
      return value * 1e-6;
    case benchmark::kMillisecond:
      return value * 1e-3;
    case benchmark::kSecond:
      return value;
  }
  return value;
}

/// A run's function name without its namespace: "choreo::BM_KernelSnake" → "BM_KernelSnake".
inline std::string FunctionName(const benchmark::BenchmarkReporter::Run& run) {
  const std::string& name = run.run_name.function_name;
  const size_t colon = name.rfind(':');
  return colon == std::string::npos ? name : name.substr(colon + 1);
}

/// The smallest of a benchmark's repetitions, registered as the "min" statistic
/// (`->ComputeStatistics("min", bench::MinOf)`): Google Benchmark computes mean, median, stddev
/// and cv only.
inline double MinOf(const std::vector<double>& values) {
  return *std::min_element(values.begin(), values.end());
}

/// The largest of a benchmark's repetitions, registered as the "max" statistic.
inline double MaxOf(const std::vector<double>& values) {
  return *std::max_element(values.begin(), values.end());
}

/// The minimum, median and (with the "max" statistic registered) maximum of a benchmark's
/// repetitions; a single run stands for all three until the aggregates of its repetitions arrive.
template <class T>
struct MinMedian {
  T min{}, median{}, max{};
  bool aggregated = false;
  void Take(const benchmark::BenchmarkReporter::Run& run, const T& value) {
    using Run = benchmark::BenchmarkReporter::Run;
    if (run.run_type == Run::RT_Iteration) {
      if (!aggregated) min = median = max = value;
    } else if (run.aggregate_name == "min" || run.aggregate_name == "median" ||
               run.aggregate_name == "max") {
      (run.aggregate_name == "min" ? min : run.aggregate_name == "max" ? max : median) = value;
      aggregated = true;
    }
  }
};

}  // namespace choreo::bench
