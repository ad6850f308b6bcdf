// Similarity of geometric components and of furniture graphs (core paper §3.4, Eq. 6-9 with
// the weights of Table 1; the earlier paper's Eq. 1-5 as an option). See docs/recognition.md.
#pragma once
#include <array>
#include <vector>

#include "domus/component.hpp"
#include "domus/model.hpp"

namespace domus {

enum class SimilarityMethod {
  graph_paper,    // core paper Eq. 6-8: 1 - sum_i w_i d_i, d_i from Eq. 7-8 with epsilon
  earlier_paper   // earlier paper Eq. 1-4: 1/2 ph + 1/4 p_sigma + 1/4 p_a, no epsilon
};

struct SimilarityParams {
  SimilarityMethod method = SimilarityMethod::graph_paper;
  // Table 1 weights (height, height deviation, area) per component type. They are normalised
  // to sum 1 when used (Eq. 10): the paper's horizontal row sums to 1.05, so its effective
  // weights are 0.619, 0.143, 0.238.
  std::array<double, 3> horizontal_weights{0.65, 0.15, 0.25};
  std::array<double, 3> vertical_weights{0.5, 0.2, 0.3};
  std::array<double, 3> leg_weights{0.5, 0.2, 0.3};
  // Earlier paper Eq. 2: ph = 1 - |h_m - h_x| / h_range; h_range is not given there: we take
  // the range of heights furniture planes occupy [m].
  double height_range_m = 1.0;
};

// Throws domus::Error(domain) for negative weights, an all-zero row, or h_range <= 0.
void validate(const SimilarityParams& p);

// The weights of one type's row, normalised to sum 1.
std::array<double, 3> normalised_weights(const SimilarityParams& p, ComponentType type);

// Eq. 7-8: d = clamp((|model - observed| - eps) / model, 0, 1). When the model value is 0 the
// difference is divided by eps instead (and d = 0 if both are 0 and the values are equal, 1
// otherwise): the paper divides by the feature value, which is undefined there.
double feature_distance(const ToleratedValue& model, double observed);

struct ComponentScore {
  double similarity = 0;          // s_Gc in [0, 1]; 0 when the types differ
  std::array<double, 3> terms{};  // graph_paper: d_i; earlier_paper: ph, p_sigma, p_a
};

// Similarity of an observed component to a model vertex (Eq. 6, or Eq. 1 of the earlier
// paper). Components of another type than the vertex have similarity 0.
ComponentScore component_similarity(const ModelVertex& vertex, const Component& observed,
                                    const SimilarityParams& params);

// Eq. 9: sum_j w_j s_j. `similarities[j]` belongs to the view's j-th vertex; a model vertex
// left unmatched has similarity 0. Throws domus::Error(domain) if the sizes differ.
double graph_similarity(const std::vector<double>& weights, const std::vector<double>& similarities);

}  // namespace domus
