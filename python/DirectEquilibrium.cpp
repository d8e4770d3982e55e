// The direct path of `equilibrium` (python/DirectEquilibrium.hpp).
#include "python/DirectEquilibrium.hpp"

#include <nlohmann/json.hpp>

#include "cli/EquilibriumResult.hpp"
#include "cli/driver/Driver.hpp"
#include "core/ParameterSet.hpp"
#include "python/DictSink.hpp"
#include "solver/equilibrium/EquilibriumConfig.hpp"

namespace granlc::python {

namespace {

// Defaults < given values, each checked when set, then the whole set (as the front end).
void applyParameters(const ParameterSet& params, const std::vector<std::pair<std::string, std::string>>& given) {
  for (const auto& [key, text] : given)
    if (params.find(key) == nullptr) params.set(key, text);  // the InputError naming the key
  for (const Parameter& p : params.all())
    for (const auto& [key, text] : given)
      if (key == p.key) p.setFromString(text);
  params.checkAll();
}

}  // namespace

DirectResult directEquilibrium(const std::vector<std::pair<std::string, std::string>>& given) {
  solver::EquilibriumConfig config;
  ParameterSet params("equilibrium");
  config.describe(params);
  applyParameters(params, given);
  cli::EquilibriumResult r;
  {
    const pybind11::gil_scoped_release unlocked;
    r = cli::computeEquilibrium(config);
  }
  DictSink sink;
  nlohmann::json summary = nlohmann::json::object();
  cli::writeEquilibrium(sink, summary, config, r);
  cli::completeSummary(summary, "equilibrium", "", params);
  return {summary.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace), sink.root()};
}

std::vector<std::string> directEquilibriumKeys() {
  solver::EquilibriumConfig config;
  ParameterSet params("equilibrium");
  config.describe(params);
  std::vector<std::string> keys;
  for (const Parameter& p : params.all()) keys.push_back(p.key);
  return keys;
}

}  // namespace granlc::python
