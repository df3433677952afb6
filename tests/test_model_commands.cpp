// The command line's model path (src/cli/model_commands.cpp), run as a user runs it:
// `deprit propagate --model` against an independent integration of Hamilton's equations,
// and its messages for bad input.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include <sys/wait.h>

namespace {

struct CommandResult {
  int status;
  std::string output;  // stdout and stderr
};

CommandResult run(const std::string& arguments) {
  const std::string command = std::string(DEPRIT_CLI) + " --quiet " + arguments + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (!pipe) return {-1, "popen failed"};
  std::string out;
  std::array<char, 4096> buffer;
  for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) out.append(buffer.data(), n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, out};
}

const std::string kPendulum = std::string(DEPRIT_SOURCE_DIR) + "/models/pendulum.toml";
const std::string kDuffing = std::string(DEPRIT_SOURCE_DIR) + "/models/duffing.toml";
const std::string kAttitude = std::string(DEPRIT_SOURCE_DIR) + "/models/attitude.toml";

std::vector<std::vector<double>> rows_of(const std::string& csv, std::string* header) {
  std::istringstream in(csv);
  std::getline(in, *header);
  std::vector<std::vector<double>> rows;
  for (std::string line; std::getline(in, line);) {
    std::vector<double> row;
    std::istringstream fields(line);
    for (std::string f; std::getline(fields, f, ',');) row.push_back(std::stod(f));
    rows.push_back(row);
  }
  return rows;
}

// The pendulum q'' = −sin q, integrated by RK4 in (q, p) from (q0, p0) to time t.
std::array<double, 2> pendulum(std::array<double, 2> x, double t, int steps) {
  const double h = t / steps;
  auto f = [](const std::array<double, 2>& y) { return std::array<double, 2>{y[1], -std::sin(y[0])}; };
  for (int k = 0; k < steps; ++k) {
    const auto k1 = f(x);
    const auto k2 = f({x[0] + h / 2 * k1[0], x[1] + h / 2 * k1[1]});
    const auto k3 = f({x[0] + h / 2 * k2[0], x[1] + h / 2 * k2[1]});
    const auto k4 = f({x[0] + h * k3[0], x[1] + h * k3[1]});
    for (int i = 0; i < 2; ++i) x[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  return x;
}

// The command: 400 samples over 200 time units, some 31 periods of a swing of
// 0.4 rad. q = √(2J) sin θ, p = √(2J) cos θ along the rows must follow the integration.
TEST(ModelPropagate, PendulumFollowsAnIntegrationOfHamiltonsEquations) {
  const CommandResult r = run("propagate --model " + kPendulum +
                    " --order 12 --state theta=1.5707963267948966,J=0.08 --t-end 200 --steps 400");
  ASSERT_EQ(r.status, 0) << r.output;
  std::string header;
  const auto rows = rows_of(r.output, &header);
  EXPECT_EQ(header, "t,theta,J");
  ASSERT_EQ(rows.size(), 401u);
  std::array<double, 2> x = {std::sqrt(0.16), 0};
  double worst = 0, t = 0;
  for (const auto& row : rows) {
    ASSERT_EQ(row.size(), 3u);
    x = pendulum(x, row[0] - t, 2048);
    t = row[0];
    const double a = std::sqrt(2 * row[2]);
    worst = std::max({worst, std::abs(a * std::sin(row[1]) - x[0]), std::abs(a * std::cos(row[1]) - x[1])});
  }
  EXPECT_EQ(rows.back()[0], 200);
  EXPECT_LT(worst, 1e-12);  // 4e-14 when written
}

// The paper's test1 through the attitude model file: Newton's method in the model's chart
// (the inclinations, [chart]) reaches the mean state at J = 10⁻³ rad, and the rows are those
// of the built-in `propagate --case test1`, whose chart is written in C++. The case's set-up
// (Section 4, docs/units.md): A = 400, C = 600 kg km², a = 13 000 km, GM = 398 600.4415
// km³/s², M₀ = C·2π/60 s⁻¹, M in units of M₀; I = 70°, J = 10⁻³, ℓ = 1, μ = ν = 0.
TEST(ModelPropagate, AttitudeModelAtTest1GivesTheBuiltInStates) {
  const double pi = 3.14159265358979323846, A = 400, C = 600, a = 13000, gm = 398600.4415;
  const double M0 = C * 2 * pi / 60, n = std::sqrt(gm / (a * a * a));
  char arguments[1024];
  std::snprintf(arguments, sizeof arguments,
                "--state ell=1,mu=0,nu=0,L=%.17g,M=1,N=%.17g --params n=%.17g,kappa=%.17g,a1=%.17g,a3=%.17g "
                "--t-end %.17g",
                std::cos(70 * pi / 180), std::cos(1e-3), n, -gm * (C - A) / (2 * a * a * a) / M0, M0 / A, M0 / C,
                30 * 2 * pi / n);
  const auto model = run("propagate --model " + kAttitude + " --order 6 --steps 20 " + arguments);
  const auto builtin = run("propagate --case test1 --order 6 --periods 30 --steps 20");
  ASSERT_EQ(model.status, 0) << model.output;
  ASSERT_EQ(builtin.status, 0) << builtin.output;
  std::string model_header, builtin_header;
  const auto x = rows_of(model.output, &model_header), y = rows_of(builtin.output, &builtin_header);
  EXPECT_EQ(model_header, "t,ell,mu,nu,L,M,N");
  ASSERT_EQ(x.size(), 21u);
  ASSERT_EQ(y.size(), 21u);
  for (std::size_t k = 0; k < x.size(); ++k)
    for (std::size_t i = 0; i < 7; ++i)  // t and the state; the built-in adds lambda
      EXPECT_NEAR(x[k][i], y[k][i], 1e-12 * std::max(1.0, std::fabs(y[k][i]))) << k << " " << i;
}

TEST(ModelPropagate, SecularTermsKeepTheMeanAction) {
  const CommandResult r = run("propagate --model " + kDuffing +
                    " --order 6 --state theta=0.3,J=0.05 --params beta=0.1 --t-end 10 --steps 5 --terms secular");
  ASSERT_EQ(r.status, 0) << r.output;
  std::string header;
  const auto rows = rows_of(r.output, &header);
  EXPECT_EQ(header, "t,theta,J");
  ASSERT_EQ(rows.size(), 6u);
  for (const auto& row : rows) EXPECT_EQ(row[2], rows[0][2]);
}

void expect_refused(const std::string& arguments, const std::string& words) {
  const CommandResult r = run(arguments);
  EXPECT_EQ(r.status, 2) << arguments << "\n" << r.output;
  EXPECT_NE(r.output.find(words), std::string::npos) << arguments << "\n" << r.output;
  EXPECT_EQ(r.output.find("\n"), r.output.size() - 1) << "one line: " << r.output;
}

TEST(ModelPropagate, BadInputIsRefusedWithOneLine) {
  const std::string p = "propagate --model " + kPendulum + " --order 4 ";
  expect_refused(p + "--state theta=1 --t-end 1", "--state has no value for 'J'");
  expect_refused(p + "--state theta=1,J=0.1,x=2 --t-end 1", "'x' is not a coordinate of the model");
  expect_refused(p + "--state theta=1,J=0.1,J=0.2 --t-end 1", "'J' is given twice");
  expect_refused(p + "--state theta=1,J=nan --t-end 1", "the value of 'J' is not a finite number");
  expect_refused(p + "--state theta=1,J=0.1", "give --t-end T");
  expect_refused(p + "--state theta=1,J=0.1 --t-end 1 --params beta=1", "'beta' is not a parameter");
  expect_refused(p + "--state theta=1,J=0.1 --t-end 1 --case test1", "excludes");
  expect_refused("propagate --model " + kPendulum + " --order 17 --state theta=1,J=0.1 --t-end 1",
                 "known only to order 16");
  expect_refused("propagate --model " + kDuffing + " --state theta=1,J=0.1 --t-end 1",
                 "no value for the parameter 'beta'");
  expect_refused("propagate --model " + kDuffing + " --state theta=1,J=0.1 --t-end 1 --params beta=1 --gauge paper",
                 "unknown gauge 'paper'");
  // |L| > M: sin I is not real, found before the theory is computed.
  expect_refused("propagate --model " + kAttitude +
                     " --order 2 --state ell=0,mu=0,nu=0,L=2,M=1,N=0.5 --params n=1e-3,kappa=-1e-7,a1=0.15,a3=0.1 --t-end 1",
                 "sI = sqrt(1 - cI^2) is not a real number at this state");
  // L = M: sin I = 0, where the theory divides by it.
  expect_refused("propagate --model " + kAttitude +
                     " --order 2 --state ell=0,mu=0,nu=0,L=1,M=1,N=0.5 --params n=1e-3,kappa=-1e-7,a1=0.15,a3=0.1 --t-end 1",
                 "sI is 0 at this state, and the theory divides by it");
}

}  // namespace
