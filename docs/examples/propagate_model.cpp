// A user's program for any model: the module emitted by
//   deprit generate --model FILE --order N --out DIR
// compiled in (deprit_add_theory), the model file read at run time for its coordinates and
// the values of its state functions, and the osculating state printed along the theory:
//   propagate_model FILE DIR/theory.json T_END STEPS NAME=VALUE...
// with a value for every angle, momentum and parameter. It also propagates with the series
// of DIR/theory.json themselves (InterpretedTheory) and prints the largest difference.
#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "deprit/io/json.hpp"
#include "deprit/io/model_file.hpp"
#include "deprit/numerics/problem_coordinates.hpp"
#include "deprit/numerics/propagator.hpp"
#include "deprit/numerics/theory_evaluator.hpp"
#include "deprit/numerics/theory_layout.hpp"
#include "theory.hpp"

int main(int argc, char** argv) try {
  using namespace deprit;
  using Module = deprit_theory::Module;
  constexpr std::size_t P = Module::angles;  // the canonical pairs of the model
  if (argc < 5) {
    std::cerr << "usage: propagate_model FILE THEORY_JSON T_END STEPS NAME=VALUE...\n";
    return 2;
  }
  const Problem problem = read_model_file(argv[1]);
  const SeriesDocument series = read_series_file(argv[2]);
  const double t_end = std::stod(argv[3]);
  const int steps = std::stoi(argv[4]);
  std::vector<std::pair<std::string, double>> parameters, given;
  for (int i = 5; i < argc; ++i) {
    const std::string a = argv[i];
    const auto eq = a.find('=');
    if (eq == std::string::npos) throw std::invalid_argument(a + " is not NAME=VALUE");
    const std::string name = a.substr(0, eq);
    const double value = std::stod(a.substr(eq + 1));
    const bool parameter = std::find(problem.parameters.begin(), problem.parameters.end(), name) != problem.parameters.end();
    (parameter ? parameters : given).emplace_back(name, value);
  }
  using Coordinates = ProblemCoordinates<double, P>;
  using Theory = CompiledTheory<Module, double, P>;
  Coordinates coordinates(problem, parameters);
  CanonicalState<double, P> osculating{};
  for (std::size_t k = 0; k < 2 * P; ++k) {
    const auto it = std::find_if(given.begin(), given.end(), [&](const auto& g) { return g.first == coordinates.coordinate_names()[k]; });
    if (it == given.end()) throw std::invalid_argument("no value for " + coordinates.coordinate_names()[k]);
    osculating[k] = it->second;
  }
  Propagator<double, Theory, Coordinates, P> propagator(Theory(layout_of(problem)), coordinates, osculating);
  using Interpreted = InterpretedTheory<double, P>;
  Propagator<double, Interpreted, Coordinates, P> interpreted(Interpreted(series, layout_of(problem)), coordinates,
                                                              osculating);
  double difference = 0;
  std::cout.precision(17);
  std::cout << "t";
  for (const auto& name : coordinates.coordinate_names()) std::cout << "," << name;
  std::cout << "\n";
  for (int k = 0; k <= steps; ++k) {
    const double t = k * (t_end / steps);
    std::cout << t;
    const auto x = propagator.state(t), y = interpreted.state(t);
    for (std::size_t i = 0; i < x.size(); ++i) {
      std::cout << "," << x[i];
      difference = std::max(difference, std::abs(x[i] - y[i]));
    }
    std::cout << "\n";
  }
  std::cerr << "largest difference between the compiled and the interpreted theory: " << difference << "\n";
} catch (const std::exception& e) {
  std::cerr << "propagate_model: " << e.what() << "\n";
  return 2;
}
