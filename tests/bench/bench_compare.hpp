#pragma once
// A benchmark main that prints, after the usual table, each target with the baseline it is
// compared to in the same run: "X is N times faster than Y" from their items per second.

#include <benchmark/benchmark.h>

#include <cstdio>
#include <map>
#include <string>
#include <vector>

namespace hem::bench {

struct Comparison {
  std::string subject;   // benchmark name of what we built
  std::string baseline;  // benchmark name of what it is compared to
  std::string what;      // one line for a person
};

class CollectingReporter : public benchmark::ConsoleReporter {
 public:
  void ReportRuns(const std::vector<Run>& runs) override {
    for (const auto& run : runs) {
      const auto it = run.counters.find("items_per_second");
      // Keyed by the family name, without "/iterations:1" and other suffixes.
      const std::string name = run.benchmark_name();
      if (it != run.counters.end())
        items_per_second[name.substr(0, name.find('/'))] = it->second.value;
    }
    ConsoleReporter::ReportRuns(runs);
  }
  std::map<std::string, double> items_per_second;
};

inline int run_with_comparisons(int argc, char** argv, const std::vector<Comparison>& comparisons) {
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  CollectingReporter reporter;
  benchmark::RunSpecifiedBenchmarks(&reporter);
  std::printf("\nComparisons (same run, same machine):\n");
  for (const auto& c : comparisons) {
    const auto s = reporter.items_per_second.find(c.subject);
    const auto b = reporter.items_per_second.find(c.baseline);
    if (s == reporter.items_per_second.end() || b == reporter.items_per_second.end()) continue;
    std::printf("  %-58s %12.4g /s vs baseline %12.4g /s: %9.1fx  (%s vs %s)\n", c.what.c_str(),
                s->second, b->second, s->second / b->second, c.subject.c_str(), c.baseline.c_str());
  }
  benchmark::Shutdown();
  return 0;
}

}  // namespace hem::bench
