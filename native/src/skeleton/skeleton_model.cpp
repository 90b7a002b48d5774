#include "mocaplabel/skeleton/skeleton_model.hpp"

#include <limits>
#include <utility>

#include "mocaplabel/core/errors.hpp"

namespace mocaplabel {

SkeletonModel::SkeletonModel(MarkerSet markers, Positions rest) : markers_(std::move(markers)), rest_(std::move(rest)) {
  if (rest_.rows() != markers_.marker_count())
    throw InvalidArgument("the skeleton model has " + std::to_string(rest_.rows()) + " rest positions for " +
                          std::to_string(markers_.marker_count()) + " markers");
  for (int m = 0; m < markers_.marker_count(); ++m)
    if (!rest_.row(m).allFinite())
      throw InvalidArgument("the rest position of marker '" + markers_.marker_names()[m] + "' is not finite");
  // Every distance the labelers use is a fraction of the template's size: a
  // template without extent (every marker at one point) gives them nothing.
  if (markers_.marker_count() == 0) throw InvalidArgument("the template has no markers");
  const double extent = (rest_.rowwise() - rest_.colwise().mean()).rowwise().norm().maxCoeff();
  if (!(extent >= kMinExtent))
    throw InvalidArgument("the template's markers (" + std::to_string(markers_.marker_count()) +
                          ") all lie within 1 mm of one point: a template must span the body");
  build_tree();
}

void SkeletonModel::build_tree() {
  const int n_markers = markers_.marker_count();
  const auto by_segment = markers_.markers_by_segment();
  const auto& seg_parent = markers_.segment_parents();
  parents_.assign(n_markers, -1);
  rest_lengths_.assign(n_markers, 0.0);

  auto nearest_pair = [&](const std::vector<int>& from, const std::vector<int>& to) {
    std::pair<int, int> best{-1, -1};
    double best_d = std::numeric_limits<double>::infinity();
    for (int a : from)
      for (int b : to) {
        double d = (rest_.row(a) - rest_.row(b)).squaredNorm();
        if (d < best_d) best_d = d, best = {a, b};
      }
    return best;
  };

  for (int s = 0; s < markers_.segment_count(); ++s) {
    const auto& own = by_segment[s];
    if (own.empty()) continue;
    // Segments without markers are skipped: link to the nearest ancestor that has some.
    int ancestor = seg_parent[s];
    while (ancestor != -1 && by_segment[ancestor].empty()) ancestor = seg_parent[ancestor];
    int anchor = own.front();
    if (ancestor != -1) {
      auto link = nearest_pair(own, by_segment[ancestor]);
      anchor = link.first;
      parents_[anchor] = link.second;
    }
    for (int m : own)
      if (m != anchor) parents_[m] = anchor;
  }
  for (int m = 0; m < n_markers; ++m)
    if (parents_[m] >= 0) rest_lengths_[m] = (rest_.row(m) - rest_.row(parents_[m])).norm();
}

}  // namespace mocaplabel
