// A user program: the emitted order-4 propagator, compiled in, propagates the paper's
// test1 for 30 orbital periods. It generates nothing itself.
//
//   build/deprit generate --order 4 --out order-4        # writes order-4/cpp/
//   cmake --install build --prefix $HOME/deprit
//   cmake -S docs/examples -B example -DCMAKE_PREFIX_PATH=$HOME/deprit -DDEPRIT_THEORY_DIR=order-4/cpp
//   cmake --build example && example/propagate_test1
//
// (docs/examples/CMakeLists.txt: find_package(deprit) and deprit_add_theory().)
#include <cstdio>

#include "deprit/model/attitude_propagation.hpp"
#include "deprit/model/cases.hpp"
#include "theory.hpp"  // the emitted module

int main() {
  using Theory = deprit::attitude::CompiledTheory<deprit_theory::Module, double>;
  const auto c = deprit::attitude::paper_case("test1");
  const deprit::AttitudePropagator<double, Theory> p({}, c.parameters, c.osculating);
  std::printf("mean elements: ell'' = %.12f, mu'' = %.12f, nu'' = %.12f\n", p.mean().ell, p.mean().mu, p.mean().nu);
  std::printf("frequencies (rad/s): n_mu = %.12e, n_nu = %.12e, n_ell = %.12e\n", p.frequencies()[0],
              p.frequencies()[1], p.frequencies()[2]);
  std::printf("%12s %14s %14s %14s %14s\n", "t (periods)", "lambda", "mu", "nu", "M");
  for (int k = 0; k <= 30; k += 5) {
    const double t = k * c.orbital_period;
    const auto s = p.state(t);
    std::printf("%12d %14.9f %14.6f %14.6f %14.12f\n", k, p.lambda(s, t), s.mu, s.nu, s.M);
  }
}
