// The C++ counterpart of bench/bench_python_equilibrium.py (docs/performance.md "Python
// module"): `granlc equilibrium`'s computation and result (cli/EquilibriumResult.hpp: the
// config's validate(), every branch, the layout and the summary, into memory instead of a
// file) for --points aspect ratios evenly spaced in [--alpha-min, --alpha-max], the other
// parameters at their defaults. Prints one JSON line: {"points", "seconds", "s2_sum"}.
// Usage: bench_equilibrium_loop [--points 10000] [--alpha-min 1.5] [--alpha-max 5]
#include <chrono>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "cli/EquilibriumResult.hpp"

namespace {

// The result kept in memory, as a program using the library would keep it.
struct MemorySink {
  std::map<std::string, std::vector<double>> datasets;
  std::map<std::string, double> numbers;
  std::map<std::string, std::string> texts;
  void write(const std::string& name, const std::vector<double>& data) { datasets[name] = data; }
  void attribute(const std::string& o, const std::string& key, double v) { numbers[o + "@" + key] = v; }
  void attribute(const std::string& o, const std::string& key, std::int64_t v) {
    numbers[o + "@" + key] = static_cast<double>(v);
  }
  void attribute(const std::string& o, const std::string& key, const std::string& v) { texts[o + "@" + key] = v; }
};

double option(int argc, char** argv, const std::string& name, double fallback) {
  for (int i = 1; i + 1 < argc; ++i)
    if (argv[i] == name) return std::atof(argv[i + 1]);
  return fallback;
}

}  // namespace

int main(int argc, char** argv) {
  const int points = static_cast<int>(option(argc, argv, "--points", 10000));
  const double lo = option(argc, argv, "--alpha-min", 1.5);
  const double hi = option(argc, argv, "--alpha-max", 5.0);
  double s2Sum = 0.0;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < points; ++i) {
    granlc::solver::EquilibriumConfig config;
    config.alpha = points > 1 ? lo + (hi - lo) * i / (points - 1) : lo;
    const granlc::cli::EquilibriumResult r = granlc::cli::computeEquilibrium(config);
    MemorySink sink;
    nlohmann::json summary = nlohmann::json::object();
    granlc::cli::writeEquilibrium(sink, summary, config, r);
    s2Sum += summary["S2"].get<double>();
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  std::printf("{\"points\": %d, \"seconds\": %.6f, \"s2_sum\": %.17g}\n", points, seconds, s2Sum);
  return 0;
}
