// Component and graph similarity (docs/recognition.md §2).
#include "domus/similarity.hpp"

#include <algorithm>
#include <cmath>

#include "domus/error.hpp"

namespace domus {

void validate(const SimilarityParams& p) {
  for (const auto* row : {&p.horizontal_weights, &p.vertical_weights, &p.leg_weights}) {
    double sum = 0;
    for (double w : *row) {
      if (!(w >= 0) || !std::isfinite(w))
        throw Error(ErrorKind::domain, "similarity weights must be finite and >= 0", "similarity_weights");
      sum += w;
    }
    if (sum <= 0) throw Error(ErrorKind::domain, "a row of similarity weights sums to 0", "similarity_weights");
  }
  if (!(p.height_range_m > 0) || !std::isfinite(p.height_range_m))
    throw Error(ErrorKind::domain, "height_range_m must be > 0", "height_range_m");
}

std::array<double, 3> normalised_weights(const SimilarityParams& p, ComponentType type) {
  const std::array<double, 3>& w = type == ComponentType::horizontal ? p.horizontal_weights
                                   : type == ComponentType::vertical ? p.vertical_weights
                                                                     : p.leg_weights;
  const double sum = w[0] + w[1] + w[2];
  return {w[0] / sum, w[1] / sum, w[2] / sum};
}

double feature_distance(const ToleratedValue& model, double observed) {
  const double diff = std::abs(model.value - observed) - model.eps;
  if (diff <= 0) return 0.0;
  const double scale = std::abs(model.value) > 0 ? std::abs(model.value) : model.eps;
  if (!(scale > 0)) return 1.0;
  return std::min(1.0, diff / scale);
}

ComponentScore component_similarity(const ModelVertex& v, const Component& c,
                                    const SimilarityParams& p) {
  ComponentScore s;
  if (v.type != c.type) return s;
  if (p.method == SimilarityMethod::graph_paper) {
    const auto w = normalised_weights(p, v.type);
    s.terms = {feature_distance(v.height, c.height), feature_distance(v.height_dev, c.height_dev),
               feature_distance(v.area, c.area)};
    s.similarity = 1.0 - (w[0] * s.terms[0] + w[1] * s.terms[1] + w[2] * s.terms[2]);
  } else {
    // a feature that is not finite matches nothing (std::clamp passed NaN through)
    auto clamp01 = [](double x) { return std::isfinite(x) ? std::clamp(x, 0.0, 1.0) : 0.0; };
    auto rel = [&](double m, double x) {
      return m > 0 ? clamp01(1.0 - std::abs(m - x) / m) : (m == x ? 1.0 : 0.0);
    };
    s.terms = {clamp01(1.0 - std::abs(v.height.value - c.height) / p.height_range_m),
               rel(v.height_dev.value, c.height_dev), rel(v.area.value, c.area)};
    s.similarity = 0.5 * s.terms[0] + 0.25 * s.terms[1] + 0.25 * s.terms[2];
  }
  s.similarity = std::clamp(s.similarity, 0.0, 1.0);
  return s;
}

double graph_similarity(const std::vector<double>& weights, const std::vector<double>& sims) {
  if (weights.size() != sims.size())
    throw Error(ErrorKind::domain, "graph_similarity: as many similarities as weights are needed", "similarities");
  double s = 0;
  for (std::size_t i = 0; i < weights.size(); ++i) {
    if (!std::isfinite(weights[i]) || !std::isfinite(sims[i]))
      throw Error(ErrorKind::domain, "graph_similarity: weights and similarities must be finite", "similarities");
    s += weights[i] * sims[i];
  }
  return s;
}

}  // namespace domus
