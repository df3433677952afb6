// The names under which a theory's propagation series are found, and their arrangement:
// the canonical pairs (q_i, p_i) in pair order, the number of averaging stages, and the
// order of the angles in the series' own symbol set. The names follow build_theory
// (docs/models.md): T<s>_direct_<coordinate> and T<s>_inverse_<coordinate> for the stages
// s = 1 … S, n_<angle> for the frequencies and rate_<coordinate> for Hamilton's equations,
// the coordinates being the angles, then the momenta, in pair order.
#pragma once

#include <cstddef>
#include <stdexcept>
#include <string>
#include <vector>

namespace deprit {

struct Problem;

struct TheoryLayout {
  std::vector<std::string> angles;   // q_1 … q_P, in pair order
  std::vector<std::string> momenta;  // p_1 … p_P, in pair order
  int stages = 0;                    // the averaging stages, 1 … S
  // The angles in the order of the series' symbol set (what the series are evaluated on);
  // empty when it is the pair order.
  std::vector<std::string> series_angles;

  std::size_t pairs() const { return angles.size(); }
  // Coordinate i of a state: angle i for i < P, then momentum i − P.
  const std::string& coordinate(std::size_t i) const {
    if (i >= 2 * pairs()) throw std::out_of_range("the theory has no coordinate " + std::to_string(i));
    return i < pairs() ? angles[i] : momenta[i - pairs()];
  }
  // "T<stage>_direct_<coordinate>" or "T<stage>_inverse_<coordinate>".
  std::string transformation(int stage, bool direct, std::size_t i) const {
    // Appended piece by piece: GCC 12 misreports "T" + std::to_string(…) (-Wrestrict).
    std::string name = "T";
    name += std::to_string(stage);
    name += direct ? "_direct_" : "_inverse_";
    name += coordinate(i);
    return name;
  }
  // "n_<angle>", the frequency of pair k's angle.
  std::string frequency(std::size_t k) const {
    if (k >= pairs()) throw std::out_of_range("the theory has no pair " + std::to_string(k));
    std::string name = "n_";
    name += angles[k];
    return name;
  }
  // "rate_<coordinate>", Hamilton's equation of coordinate i.
  std::string rate(std::size_t i) const {
    std::string name = "rate_";
    name += coordinate(i);
    return name;
  }
  // For each angle of the series' symbol set, the pair it belongs to. std::invalid_argument
  // if series_angles is not a permutation of the angles.
  std::vector<std::size_t> series_angle_pairs() const {
    if (series_angles.empty()) {
      std::vector<std::size_t> identity(pairs());
      for (std::size_t k = 0; k < pairs(); ++k) identity[k] = k;
      return identity;
    }
    if (series_angles.size() != pairs())
      throw std::invalid_argument("the theory's series have " + std::to_string(series_angles.size()) + " angles, not " +
                                  std::to_string(pairs()));
    std::vector<std::size_t> pair_of(pairs(), pairs());
    std::vector<bool> used(pairs(), false);
    for (std::size_t j = 0; j < pairs(); ++j) {
      for (std::size_t k = 0; k < pairs(); ++k)
        if (angles[k] == series_angles[j] && !used[k]) {
          pair_of[j] = k;
          used[k] = true;
          break;
        }
      if (pair_of[j] == pairs())
        throw std::invalid_argument("the series' angle '" + series_angles[j] + "' is not one of the pairs' angles");
    }
    return pair_of;
  }
};

// The layout of a problem's theory (model/problem.hpp): its canonical pairs, its plan's
// stages, and the angles in the order of its symbol set.
TheoryLayout layout_of(const Problem& problem);

}  // namespace deprit
