#include "paper_commands.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <vector>

#include "deprit/io/json.hpp"
#include "deprit/io/output_file.hpp"
#include "deprit/io/text.hpp"
#include "deprit/model/attitude_propagation.hpp"
#include "deprit/model/cases.hpp"
#include "deprit/model/theory.hpp"

namespace deprit::cli {

namespace {

constexpr const char* kGMHelp = "Earth's GM in km^3/s^2 (default 398600.4415, the value of the paper's printed states)";
constexpr const char* kSpinHelp =
    "What 1 rotation per minute fixes: axial (M0 = C 2pi/60 s^-1, the paper's) or total (|omega| = 2pi/60 s^-1)";
constexpr const char* kGaugeHelp =
    "Generator gauge: zero-mean, or paper (the first transformation's generator that the printed (3.5) implies, "
    "docs/errata.md)";

// Per order of each transformation: terms and seconds, on stderr (none with --quiet).
attitude::TheoryProgress progress_printer(bool quiet) {
  if (quiet) return {};
  return [](int stage, int m, std::size_t terms, double s) {
    std::cerr << "deprit: transformation " << stage << " (" << (stage == 1 ? "mu" : "ell") << "), order " << m << ": "
              << terms << " terms, " << std::fixed << std::setprecision(3) << s << " s\n"
              << std::defaultfloat;
  };
}

void print_hamiltonian() {
  auto symbols = attitude::symbol_set();
  auto h = attitude::ordered_hamiltonian(symbols);
  std::cout << "Hamiltonian (3.1), K = sum_m H_m/m!, in Andoyer variables (N = M cJ, L = M cI):\n";
  for (std::size_t m = 0; m < h.size(); ++m) std::cout << "H_" << m << " = " << to_text(h[m]) << "\n";
}

}  // namespace

const char* const kPaperStateHelp = "the osculating ell,mu,nu,L,M,N at t = 0 (rad, internal units)";
const char* const kPaperParamsHelp = "a1,a3,n,kappa (1/s)";
const char* const kPaperGaugeHelp = kGaugeHelp;


// The double-averaged initial state of one of the paper's cases (Section 4).
void PaperCommands::mean(const MeanOptions& o, bool quiet) {
  const attitude::PaperCase c = attitude::paper_case(o.case_name, o.gm, attitude::parse_spin_rate(o.spin));
  const attitude::Theory theory = attitude::build_theory(o.order, parse_gauge(o.gauge), progress_printer(quiet), true);
  const SeriesDocument doc{theory.symbols, attitude::named_series(theory)};
  const MeanMethod method = o.method == "series" ? MeanMethod::series : MeanMethod::newton;
  using Interpreted = attitude::InterpretedTheory<double>;
  AttitudePropagator<double, Interpreted> p(Interpreted(doc), c.parameters, c.osculating, method);
  const AndoyerState<double>& m = p.mean();
  const auto& f = p.frequencies();
  const auto& q = c.parameters;
  if (o.json) {
    // Every string through json_quoted: a warning may quote a user's number or name.
    std::cout << "{\"case\": " << json_quoted(c.name) << ", \"order\": " << o.order
              << ", \"gauge\": " << json_quoted(o.gauge) << ", \"method\": " << json_quoted(o.method)
              << ", \"gm\": " << number(o.gm) << ", \"spin\": " << json_quoted(o.spin) << ",\n \"ell\": " << number(m.ell) << ", \"mu\": " << number(m.mu)
              << ", \"nu\": " << number(m.nu) << ", \"L\": " << number(m.L) << ", \"M\": " << number(m.M)
              << ", \"N\": " << number(m.N) << ",\n \"params\": {\"a1\": " << number(q.a1) << ", \"a3\": " << number(q.a3)
              << ", \"n\": " << number(q.n) << ", \"kappa\": " << number(q.kappa) << "},\n \"frequencies\": {\"n_mu\": "
              << number(f[0]) << ", \"n_nu\": " << number(f[1]) << ", \"n_ell\": " << number(f[2])
              << "},\n \"units\": {\"time\": \"s\", \"angles\": \"rad\", \"momentum\": \"initial M = "
              << number(c.angular_momentum) << " kg km^2/s\", \"orbital_period_s\": " << number(c.orbital_period)
              << "},\n \"warnings\": [";
    for (std::size_t i = 0; i < p.warnings().size(); ++i) std::cout << (i ? ", " : "") << json_quoted(p.warnings()[i]);
    std::cout << "]}\n";
    return;
  }
  std::cout << "Double-averaged initial state of " << c.name << " (order " << o.order << ", " << o.method << "):\n"
            << "  ell'' = " << number(m.ell) << " rad\n  mu''  = " << number(m.mu) << " rad\n  nu''  = " << number(m.nu)
            << " rad\n  L''   = " << number(m.L) << "\n  M'    = " << number(m.M) << "\n  N     = " << number(m.N)
            << "\nSecular frequencies (rad/s): n_mu = " << number(f[0]) << ", n_nu = " << number(f[1])
            << ", n_ell = " << number(f[2]) << "\nParameters (1/s): a1 = " << number(q.a1) << ", a3 = " << number(q.a3)
            << ", n = " << number(q.n) << ", kappa = " << number(q.kappa) << "\n";
  for (const auto& w : p.warnings()) std::cout << "warning: " << w << "\n";
}


void propagate_paper(const PropagateRequest& r, const PaperPropagateOptions& o, bool quiet) {
  AttitudeParameters<double> params{};
  AndoyerState<double> state{};
  if (!o.case_name.empty()) {
    const auto c = attitude::paper_case(o.case_name, o.gm, attitude::parse_spin_rate(o.spin));
    params = c.parameters;
    state = c.osculating;
  }
  bool have_state = !o.case_name.empty(), have_params = have_state;
  if (!o.input.empty()) {
    // {"state": {"ell": …, "mu": …, "nu": …, "L": …, "M": …, "N": …}, "params": {"a1": …, "a3": …, "n": …, "kappa": …}}
    const NumberTable table = read_number_table_file(o.input);
    for (const auto& [group, values] : table)
      if (group != "state" && group != "params")
        throw std::invalid_argument(o.input + ": unknown member \"" + shortened(group) +
                                    "\" (only \"state\" and \"params\" are allowed)");
    auto take = [&](const char* group, std::initializer_list<const char*> names) {
      auto g = std::find_if(table.begin(), table.end(), [&](const auto& e) { return e.first == group; });
      if (g == table.end()) throw std::invalid_argument(o.input + ": no \"" + group + "\" object");
      std::vector<double> v;
      for (const char* name : names) {
        auto it = std::find_if(g->second.begin(), g->second.end(), [&](const auto& e) { return e.first == name; });
        if (it == g->second.end()) throw std::invalid_argument(o.input + ": \"" + group + "\" lacks \"" + name + "\"");
        v.push_back(it->second);
      }
      if (v.size() != g->second.size())
        throw std::invalid_argument(o.input + ": \"" + group + "\" has members other than " + [&] {
          std::string list;
          for (const char* name : names) list += (list.empty() ? "" : ", ") + std::string(name);
          return list;
        }());
      return v;
    };
    const auto v = take("state", {"ell", "mu", "nu", "L", "M", "N"});
    state = AndoyerState<double>::from_array({v[0], v[1], v[2], v[3], v[4], v[5]});
    const auto q = take("params", {"a1", "a3", "n", "kappa"});
    params = {q[0], q[1], q[2], q[3]};
    have_state = have_params = true;
  }
  have_state = have_state || !r.state.empty();
  have_params = have_params || !r.params.empty();
  if (!r.state.empty()) state = AndoyerState<double>::from_array([&] {
    const auto v = numbers_of(r.state, 6, "--state (ell,mu,nu,L,M,N)");
    return std::array<double, 6>{v[0], v[1], v[2], v[3], v[4], v[5]};
  }());
  if (!r.params.empty()) {
    const auto v = numbers_of(r.params, 4, "--params (a1,a3,n,kappa)");
    params = {v[0], v[1], v[2], v[3]};
  }
  if (!have_state || !have_params) throw std::invalid_argument("give --case, --input FILE, or both --state and --params");
  check_andoyer(state, params);  // before the theory is built: bad input is reported alone
  std::vector<double> times;
  if (!r.times_file.empty()) {
    times = read_times(r.times_file);
  } else {
    const double period = 2 * std::numbers::pi / params.n;
    for (int k = 0; k <= r.steps; ++k) times.push_back(k * (o.periods * period) / r.steps);
    if (!std::all_of(times.begin(), times.end(), [](double t) { return std::isfinite(t); }))
      throw std::invalid_argument("--periods " + shortened(number(o.periods)) + " with n = " + shortened(number(params.n)) +
                                  " gives times beyond the range of double");
  }
  if (!r.out.empty() && std::filesystem::is_directory(r.out))
    throw std::invalid_argument("--out " + r.out + " is a directory; name the CSV file");
  // Opened before the theory is built, so that an unwritable --out is reported at once.
  std::optional<AtomicFile> file;
  if (!r.out.empty()) file.emplace(r.out);
  const attitude::Theory theory = attitude::build_theory(r.order, Gauge::zero_mean, progress_printer(quiet), true);
  const SeriesDocument doc{theory.symbols, attitude::named_series(theory)};
  using Interpreted = attitude::InterpretedTheory<double>;
  AttitudePropagator<double, Interpreted> p(Interpreted(doc), params, state,
                                            r.method == "series" ? MeanMethod::series : MeanMethod::newton);
  for (const auto& w : p.warnings()) std::cerr << "deprit: warning: " << w << "\n";
  const TheoryTerms terms = r.terms == "secular" ? TheoryTerms::secular : TheoryTerms::full;
  auto row = [&](double t) {
    const auto s = p.state(t, terms);
    return number(t) + ',' + number(s.ell) + ',' + number(s.mu) + ',' + number(s.nu) + ',' + number(s.L) + ',' +
           number(s.M) + ',' + number(s.N) + ',' + number(p.lambda(s, t)) + '\n';
  };
  write_rows("t,ell,mu,nu,L,M,N,lambda\n", times, row, file);
}

void PaperCommands::add_subcommands(CLI::App& app, const bool& quiet, const Examples& example) {
  auto* ham = app.add_subcommand("hamiltonian", "Print the ordered Hamiltonian (3.1) of the attitude model");
  ham->footer(example({"hamiltonian"}));
  ham->callback(print_hamiltonian);

    auto* me = app.add_subcommand("mean", "The double-averaged initial state of the paper's test cases (Section 4)");
  me->add_option("--case", mean_.case_name, "test1 (I = 70 deg, J = 1e-3 rad) or test2 (cos I = cos J = sqrt(1/3))")
      ->required()
      ->check(CLI::IsMember({"test1", "test2"}));
  me->add_option("--order", mean_.order, "Order N of the theory (1.." + std::to_string(attitude::kMaxOrder) + ")")
      ->check(integer_from(1, attitude::kMaxOrder));
  me->add_option("--gauge", mean_.gauge, kGaugeHelp)
      ->check(CLI::IsMember({"zero-mean", "paper"}));
  me->add_option("--method", mean_.method, "newton: invert the direct transformations; series: the inverse series")
      ->check(CLI::IsMember({"newton", "series"}));
  me->add_option("--gm", mean_.gm, kGMHelp)->check(positive_finite());
  me->add_option("--spin", mean_.spin, kSpinHelp)->check(CLI::IsMember({"axial", "total"}));
  me->add_flag("--json", mean_.json, "Print a JSON object");
  me->footer(example({"mean --case test1 --json"}));
  me->callback([this, &quiet] { mean(mean_, quiet); });

  auto* cmp = app.add_subcommand("compare", "The paper's Section 4 experiments: the theory against a numerical integration");
  cmp->add_option("--case", compare_.options.case_name, "test1 or test2")->check(CLI::IsMember({"test1", "test2"}));
  cmp->add_option("--order", compare_.options.order, "Order N of the theory (1.." + std::to_string(attitude::kMaxOrder) + ")")
      ->check(integer_from(1, attitude::kMaxOrder));
  cmp->add_option("--orders", compare_.orders, "A..B: the maximum errors of the full theory for each order instead");
  cmp->add_option("--periods", compare_.options.periods, "Orbital periods to integrate")->check(positive_finite());
  cmp->add_option("--samples", compare_.options.samples, "Number of time steps of the output")->check(integer_from(1, 10000000));
  cmp->add_option("--gm", compare_.options.gm, kGMHelp)->check(positive_finite());
  cmp->add_option_function<std::string>(
         "--spin", [this, &quiet](const std::string& s) { compare_.options.spin = attitude::parse_spin_rate(s); }, kSpinHelp)
      ->check(CLI::IsMember({"axial", "total"}));
  cmp->add_option("--reference", compare_.reference,
                  "Reference integration: auto (= extended: long double, split from the unperturbed rotation), "
                  "double, or quad (float128, the slow independent check)")
      ->check(CLI::IsMember({"auto", "double", "extended", "quad"}));
  cmp->add_option("--out", compare_.out, "Output directory")->required();
  cmp->footer(example({"compare --case test1 --order 4 --periods 30 --out /tmp/test1",
                       "compare --case test2 --order 6 --periods 1 --out /tmp/test2",
                       "compare --case test1 --orders 2..6 --periods 1 --out /tmp/sweep"}));
  cmp->callback([this, &quiet] { run_compare(compare_, quiet); });
}

std::vector<CLI::Option*> PaperCommands::add_propagate_options(CLI::App& pr) {
  std::vector<CLI::Option*> options;
  options.push_back(pr.add_option("--case", propagate_.case_name, "test1 or test2")->check(CLI::IsMember({"test1", "test2"})));
  options.push_back(pr.add_option("--input", propagate_.input,
                                  "JSON file {\"state\": {\"ell\": ..., \"mu\", \"nu\", \"L\", \"M\", \"N\"}, \"params\": "
                                  "{\"a1\", \"a3\", \"n\", \"kappa\"}}; --state and --params override it"));
  options.push_back(pr.add_option("--periods", propagate_.periods, "Orbital periods P (with --steps)")->check(positive_finite()));
  options.push_back(pr.add_option("--gm", propagate_.gm, std::string(kGMHelp) + " (with --case)")->check(positive_finite()));
  options.push_back(pr.add_option("--spin", propagate_.spin, std::string(kSpinHelp) + " (with --case)")
                        ->check(CLI::IsMember({"axial", "total"})));
  return options;
}

}  // namespace deprit::cli
