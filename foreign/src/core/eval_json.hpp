// JSON shared by the reports of the two evaluations (sim_eval.cpp, rec_eval.cpp).
#pragma once
#include <nlohmann/json.hpp>

#include "domus/sim_eval.hpp"

namespace domus::sim::detail {

// An error statistic; with nothing counted its median and p90 are null (docs/evaluation.md), not 0.
inline nlohmann::json stat_json(const Stat& x) {
  using nlohmann::json;
  return x.n ? json{{"n", x.n}, {"median", x.median}, {"p90", x.p90}} : json{{"n", 0}, {"median", nullptr}, {"p90", nullptr}};
}

}  // namespace domus::sim::detail
