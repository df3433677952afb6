// The deprit command line.
#include <CLI/CLI.hpp>
#include <charconv>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <malloc.h>
#include <unistd.h>
#include <numbers>
#include <sstream>
#include <iostream>

#include "compare.hpp"
#include "deprit/emit/cpp.hpp"
#include "deprit/io/json.hpp"
#include "deprit/io/latex.hpp"
#include "deprit/io/text.hpp"
#include "deprit/model/attitude.hpp"
#include "deprit/model/cases.hpp"
#include "deprit/model/theory.hpp"
#include "deprit/model/theory_document.hpp"
#include "deprit/numerics/propagator.hpp"
#include "deprit/numerics/theory_evaluator.hpp"

namespace {
using namespace deprit;

struct GenerateOptions {
  int order = 4;
  std::string gauge = "zero-mean";
  std::string out;
  std::string cpp_out;  // default: OUT/cpp
  bool no_transforms = false;
  bool no_cpp = false;
};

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

struct MeanOptions {
  std::string case_name;
  int order = 4;
  std::string gauge = "paper";  // the printed states of Section 4 are of this gauge (docs/units.md)
  std::string method = "newton";
  double gm = attitude::kPaperGM;
  std::string spin = "axial";
  bool json = false;
};

// The shortest decimal that reads back as v.
std::string number(double v) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}

// The double-averaged initial state of one of the paper's cases (Section 4).
void mean(const MeanOptions& o, bool quiet) {
  const attitude::PaperCase c = attitude::paper_case(o.case_name, o.gm, attitude::parse_spin_rate(o.spin));
  const attitude::Theory theory = attitude::build_theory(o.order, parse_gauge(o.gauge), progress_printer(quiet), true);
  const SeriesDocument doc{theory.symbols, attitude::named_series(theory)};
  const MeanMethod method = o.method == "series" ? MeanMethod::series : MeanMethod::newton;
  AttitudePropagator<double, InterpretedTheory<double>> p(InterpretedTheory<double>(doc), c.parameters, c.osculating,
                                                          method);
  const AndoyerState<double>& m = p.mean();
  const auto& f = p.frequencies();
  const auto& q = c.parameters;
  if (o.json) {
    std::cout << "{\"case\": \"" << c.name << "\", \"order\": " << o.order << ", \"gauge\": \"" << o.gauge
              << "\", \"method\": \"" << o.method << "\", \"gm\": " << number(o.gm) << ", \"spin\": \"" << o.spin
              << "\",\n \"ell\": " << number(m.ell) << ", \"mu\": " << number(m.mu)
              << ", \"nu\": " << number(m.nu) << ", \"L\": " << number(m.L) << ", \"M\": " << number(m.M)
              << ", \"N\": " << number(m.N) << ",\n \"params\": {\"a1\": " << number(q.a1) << ", \"a3\": " << number(q.a3)
              << ", \"n\": " << number(q.n) << ", \"kappa\": " << number(q.kappa) << "},\n \"frequencies\": {\"n_mu\": "
              << number(f[0]) << ", \"n_nu\": " << number(f[1]) << ", \"n_ell\": " << number(f[2])
              << "},\n \"units\": {\"time\": \"s\", \"angles\": \"rad\", \"momentum\": \"initial M = "
              << number(c.angular_momentum) << " kg km^2/s\", \"orbital_period_s\": " << number(c.orbital_period)
              << "},\n \"warnings\": [";
    for (std::size_t i = 0; i < p.warnings().size(); ++i) std::cout << (i ? ", " : "") << "\"" << p.warnings()[i] << "\"";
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

struct ShowOptions {
  std::string name, theory, format = "text";
};

// One series of a generated theory.
void show(const ShowOptions& o) {
  const SeriesDocument doc = read_series_file(o.theory);
  const Series* f = doc.find(o.name);
  if (!f) throw std::invalid_argument("no series '" + o.name + "' in " + o.theory);
  if (o.format == "json")
    std::cout << write_series_json(SeriesDocument{doc.symbols, {{o.name, *f}}});
  else if (o.format == "latex")
    std::cout << latex_equation(attitude::latex_left_side(o.name), *f, attitude::latex_notation(attitude::variables_of(o.name)));
  else
    std::cout << to_text(*f) << "\n";
}

struct LatexOptions {
  std::string theory, out;
  bool brief = false, no_pdf = false, strict = false;
};

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The whole theory as a LaTeX document, and its PDF when pdflatex is installed.
void latex_document(const LatexOptions& o, bool quiet) {
  namespace fs = std::filesystem;
  const SeriesDocument doc = read_series_file(o.theory);
  attitude::DocumentOptions options;
  options.brief = o.brief;
  const std::string tex = attitude::theory_latex_document(doc, options);
  const fs::path out = o.out.empty() ? fs::path(o.theory).replace_filename("theory.tex") : fs::path(o.out);
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  {
    std::ofstream file(out, std::ios::binary);
    file << tex;
    if (!file) throw std::runtime_error("cannot write " + out.string());
  }
  if (!quiet) std::cerr << "deprit: wrote " << out.string() << "\n";
  if (o.no_pdf) return;
  if (!cli::on_path("pdflatex")) {
    if (o.strict) throw std::runtime_error("pdflatex is not installed (Debian: texlive-latex-base texlive-latex-extra)");
    std::cerr << "deprit: pdflatex not found, no PDF (Debian: texlive-latex-base texlive-latex-extra)\n";
    return;
  }
  // In a scratch directory, so that only the PDF lands beside the .tex; a fixed
  // SOURCE_DATE_EPOCH makes the PDF the same bytes on every run.
  const fs::path work = fs::temp_directory_path() / ("deprit-latex-" + std::to_string(::getpid()));
  fs::create_directories(work);
  const fs::path src = work / "theory.tex";
  fs::copy_file(out, src, fs::copy_options::overwrite_existing);
  const std::string command = "cd " + shell_quote(work.string()) +
                              " && SOURCE_DATE_EPOCH=0 FORCE_SOURCE_DATE=1 pdflatex -interaction=nonstopmode "
                              "-halt-on-error theory.tex >/dev/null 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream log(work / "theory.log");
  std::string line;
  int overfull = 0;
  std::string first_error;
  while (std::getline(log, line)) {
    if (line.rfind("Overfull \\hbox", 0) == 0 || line.rfind("Overfull \\vbox", 0) == 0) ++overfull;
    if (first_error.empty() && line.rfind("! ", 0) == 0) first_error = line.substr(2);
  }
  const fs::path pdf = fs::path(out).replace_extension(".pdf");
  const bool ok = status == 0 && fs::exists(work / "theory.pdf");
  if (ok) fs::copy_file(work / "theory.pdf", pdf, fs::copy_options::overwrite_existing);
  const fs::path kept_log = work / "theory.log";
  fs::path failed_log = fs::path(out).replace_extension(".log");
  if (!ok && fs::exists(kept_log)) fs::copy_file(kept_log, failed_log, fs::copy_options::overwrite_existing);
  fs::remove_all(work);
  if (!ok)
    throw std::runtime_error("pdflatex failed on " + out.string() + (first_error.empty() ? "" : ": " + first_error) +
                             " (log: " + failed_log.string() + ")");
  if (!quiet) std::cerr << "deprit: wrote " << pdf.string() << " (" << overfull << " overfull boxes)\n";
  if (o.strict && overfull > 0)
    throw std::runtime_error(std::to_string(overfull) + " overfull boxes in " + pdf.string());
}

struct PropagateOptions {
  std::string case_name, state, params, input, times_file, out, terms = "full", method = "newton";
  int order = 4;
  double periods = 1, gm = attitude::kPaperGM;
  std::string spin = "axial";
  int steps = 100;
};

std::vector<double> numbers_of(const std::string& text, std::size_t count, const char* what) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    std::size_t used = 0;
    double x = 0;
    try {
      x = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used != item.size() || !std::isfinite(x)) throw std::invalid_argument(std::string(what) + ": '" + item + "' is not a number");
    v.push_back(x);
  }
  if (v.size() != count)
    throw std::invalid_argument(std::string(what) + " needs " + std::to_string(count) + " comma-separated numbers");
  return v;
}

// The osculating state along the theory, as CSV.
void propagate(const PropagateOptions& o, bool quiet) {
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
  have_state = have_state || !o.state.empty();
  have_params = have_params || !o.params.empty();
  if (!o.state.empty()) state = AndoyerState<double>::from_array([&] {
    const auto v = numbers_of(o.state, 6, "--state (ell,mu,nu,L,M,N)");
    return std::array<double, 6>{v[0], v[1], v[2], v[3], v[4], v[5]};
  }());
  if (!o.params.empty()) {
    const auto v = numbers_of(o.params, 4, "--params (a1,a3,n,kappa)");
    params = {v[0], v[1], v[2], v[3]};
  }
  if (!have_state || !have_params) throw std::invalid_argument("give --case, --input FILE, or both --state and --params");
  std::vector<double> times;
  if (!o.times_file.empty()) {
    std::ifstream in(o.times_file);
    if (!in) throw std::invalid_argument("cannot read " + o.times_file);
    std::string line;
    for (int n = 1; std::getline(in, line); ++n) {
      if (line.empty()) continue;
      std::size_t used = 0;
      double t = 0;
      try {
        t = std::stod(line, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || !std::isfinite(t))
        throw std::invalid_argument(o.times_file + ":" + std::to_string(n) + ": expected a time in seconds");
      times.push_back(t);
    }
  } else {
    const double period = 2 * std::numbers::pi / params.n;
    for (int k = 0; k <= o.steps; ++k) times.push_back(k * o.periods * period / o.steps);
  }
  check_andoyer(state, params);  // before the theory is built: bad input is reported alone
  const attitude::Theory theory = attitude::build_theory(o.order, Gauge::zero_mean, progress_printer(quiet), true);
  const SeriesDocument doc{theory.symbols, attitude::named_series(theory)};
  AttitudePropagator<double, InterpretedTheory<double>> p(InterpretedTheory<double>(doc), params, state,
                                                          o.method == "series" ? MeanMethod::series : MeanMethod::newton);
  for (const auto& w : p.warnings()) std::cerr << "deprit: warning: " << w << "\n";
  std::ofstream file;
  if (!o.out.empty()) {
    file.open(o.out);
    if (!file) throw std::invalid_argument("cannot write " + o.out);
  }
  std::ostream& out = o.out.empty() ? std::cout : file;
  out << "t,ell,mu,nu,L,M,N,lambda\n";
  const TheoryTerms terms = o.terms == "secular" ? TheoryTerms::secular : TheoryTerms::full;
  for (double t : times) {
    const auto s = p.state(t, terms);
    out << number(t) << ',' << number(s.ell) << ',' << number(s.mu) << ',' << number(s.nu) << ',' << number(s.L) << ','
        << number(s.M) << ',' << number(s.N) << ',' << number(p.lambda(s, t)) << '\n';
  }
}

void generate(const GenerateOptions& o, bool quiet) {
  const attitude::Theory theory =
      attitude::build_theory(o.order, parse_gauge(o.gauge), progress_printer(quiet), !o.no_transforms);
  std::filesystem::create_directories(o.out);
  const std::string path = (std::filesystem::path(o.out) / "theory.json").string();
  write_series_file(path, SeriesDocument{theory.symbols, attitude::named_series(theory),
                                         {{"order", std::to_string(o.order)}, {"gauge", to_string(theory.gauge)}}});
  if (!quiet) std::cerr << "deprit: wrote " << path << "\n";
  if (o.no_cpp) return;
  // The C++ module: the secular frequencies, every transformation equation and the
  // equations of motion.
  std::vector<std::pair<std::string, Series>> emitted = {
      {"n_mu", theory.n_mu}, {"n_nu", theory.n_nu}, {"n_ell", theory.n_ell}};
  emitted.insert(emitted.end(), theory.transformations.begin(), theory.transformations.end());
  // The non-averaged equations of motion, for the numerical integration the theory is
  // compared with.
  emitted.insert(emitted.end(), theory.equations_of_motion.begin(), theory.equations_of_motion.end());
  CppModuleOptions options;
  options.banner = "deprit theory of order " + std::to_string(o.order) + ", gauge " + o.gauge + ".";
  const auto cpp = o.cpp_out.empty() ? std::filesystem::path(o.out) / "cpp" : std::filesystem::path(o.cpp_out);
  // Stale files of an earlier module (another unit count) must not survive; only files
  // that look like the emitter's own are removed, whatever directory the user named.
  std::filesystem::create_directories(cpp);
  for (const auto& entry : std::filesystem::directory_iterator(cpp)) {
    const std::string name = entry.path().filename().string();
    const bool ours = name == "theory.hpp" || (name.rfind("tables_", 0) == 0 && entry.path().extension() == ".cpp");
    if (ours && entry.is_regular_file()) std::filesystem::remove(entry.path());
  }
  for (const auto& f : emit_cpp(emitted, options)) {
    std::ofstream out(cpp / f.name, std::ios::binary);
    out << f.text;
    if (!out) throw std::runtime_error("cannot write " + (cpp / f.name).string());
  }
  if (!quiet) std::cerr << "deprit: wrote " << cpp.string() << "/\n";
}
}  // namespace

constexpr const char* kGMHelp = "Earth's GM in km^3/s^2 (default 398600.4415, the value of the paper's printed states)";
constexpr const char* kSpinHelp =
    "What 1 rotation per minute fixes: axial (M0 = C 2pi/60 s^-1, the paper's) or total (|omega| = 2pi/60 s^-1)";
constexpr const char* kGaugeHelp =
    "Generator gauge: zero-mean, or paper (the first transformation's generator that the printed (3.5) implies, "
    "docs/errata.md)";

int main(int argc, char** argv) {
  // A theory is built by thousands of products whose tables of up to hundreds of MB live
  // for one product each. glibc would return each to the system and take it back from
  // zeroed pages, a page fault per 4 KiB: keep freed memory in the process instead.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  CLI::App app{"deprit: Deprit's Lie-transform method for the attitude of an oblate satellite under gravity-gradient "
               "torque (San-Juan, Lopez & Lopez 2012)"};
  app.require_subcommand(1);
  app.fallthrough();  // --quiet after the subcommand too
  // The examples of --help name the program as it was invoked (build/deprit from the
  // repository, deprit when installed), so that they work when pasted.
  const std::string prog = argc > 0 && std::string(argv[0]).find('/') != std::string::npos ? argv[0] : "deprit";
  auto example = [&](std::initializer_list<const char*> lines) {
    std::string text = lines.size() > 1 ? "Examples:" : "Example:";
    for (const char* l : lines) text += "\n  " + prog + " " + l;
    return text;
  };
  bool quiet = false;
  app.add_flag("--quiet,-q", quiet, "No progress messages on stderr");

  auto* ham = app.add_subcommand("hamiltonian", "Print the ordered Hamiltonian (3.1) of the attitude model");
  ham->footer(example({"hamiltonian"}));
  ham->callback(print_hamiltonian);

  GenerateOptions gen;
  auto* g = app.add_subcommand("generate", "Compute the double-averaged theory to a given order and write DIR/theory.json");
  g->add_option("--order", gen.order, "Order N of the theory (1.." + std::to_string(attitude::kMaxOrder) + ")")
      ->check(CLI::Range(1, attitude::kMaxOrder));
  g->add_option("--gauge", gen.gauge, kGaugeHelp)
      ->check(CLI::IsMember({"zero-mean", "paper"}));
  g->add_option("--out", gen.out, "Output directory")->required();
  g->add_option("--cpp-out", gen.cpp_out, "Directory of the emitted C++ module (default: OUT/cpp; replaced)");
  g->add_flag("--no-transforms", gen.no_transforms, "Normal form, generators and frequencies only");
  g->add_flag("--no-cpp", gen.no_cpp, "Write theory.json only, no C++ module");
  g->footer(example({"generate --order 6 --out order-6", "generate --order 12 --no-transforms --no-cpp --out order-12"}));
  g->callback([&] { generate(gen, quiet); });

  MeanOptions mo;
  auto* me = app.add_subcommand("mean", "The double-averaged initial state of the paper's test cases (Section 4)");
  me->add_option("--case", mo.case_name, "test1 (I = 70 deg, J = 1e-3 rad) or test2 (cos I = cos J = sqrt(1/3))")
      ->required()
      ->check(CLI::IsMember({"test1", "test2"}));
  me->add_option("--order", mo.order, "Order N of the theory (1.." + std::to_string(attitude::kMaxOrder) + ")")
      ->check(CLI::Range(1, attitude::kMaxOrder));
  me->add_option("--gauge", mo.gauge, kGaugeHelp)
      ->check(CLI::IsMember({"zero-mean", "paper"}));
  me->add_option("--method", mo.method, "newton: invert the direct transformations; series: the inverse series")
      ->check(CLI::IsMember({"newton", "series"}));
  me->add_option("--gm", mo.gm, kGMHelp)->check(CLI::PositiveNumber);
  me->add_option("--spin", mo.spin, kSpinHelp)->check(CLI::IsMember({"axial", "total"}));
  me->add_flag("--json", mo.json, "Print a JSON object");
  me->footer(example({"mean --case test1 --json"}));
  me->callback([&] { mean(mo, quiet); });

  ShowOptions so;
  auto* sh = app.add_subcommand("show", "Print one series of a generated theory");
  sh->add_option("name", so.name, "Series name, e.g. n_mu, K2_4, T1_direct_mu")->required();
  sh->add_option("--theory", so.theory, "theory.json written by deprit generate")->required();
  sh->add_option("--format", so.format, "text, latex or json")->check(CLI::IsMember({"text", "latex", "json"}));
  sh->footer(example({"show n_mu --theory series/order-4/theory.json --format latex"}));
  sh->callback([&] { show(so); });

  LatexOptions lo;
  auto* lx = app.add_subcommand("latex", "The whole theory as a LaTeX document (and PDF, when pdflatex is installed)");
  lx->add_option("--theory", lo.theory, "theory.json written by deprit generate")->required();
  lx->add_option("--out", lo.out, "The .tex file (default: theory.tex beside theory.json); the PDF goes beside it");
  lx->add_flag("--brief", lo.brief, "Only (3.1), (3.5), (3.7) and (3.9): no generators or transformation equations");
  lx->add_flag("--no-pdf", lo.no_pdf, "Do not run pdflatex");
  lx->add_flag("--strict", lo.strict, "Fail when pdflatex is missing or reports overfull boxes");
  lx->footer(example({"latex --theory series/order-4/theory.json --out /tmp/order-4/theory.tex"}));
  lx->callback([&] { latex_document(lo, quiet); });

  PropagateOptions po;
  auto* pr = app.add_subcommand("propagate", "The osculating attitude along the theory, as CSV (t,ell,mu,nu,L,M,N,lambda)");
  pr->add_option("--case", po.case_name, "test1 or test2")->check(CLI::IsMember({"test1", "test2"}));
  pr->add_option("--state", po.state, "Osculating ell,mu,nu,L,M,N at t = 0 (rad, internal units)");
  pr->add_option("--params", po.params, "a1,a3,n,kappa (1/s)");
  pr->add_option("--input", po.input,
                 "JSON file {\"state\": {\"ell\": ..., \"mu\", \"nu\", \"L\", \"M\", \"N\"}, \"params\": {\"a1\", \"a3\", \"n\", \"kappa\"}}; "
                 "--state and --params override it");
  pr->add_option("--order", po.order, "Order N of the theory (1.." + std::to_string(attitude::kMaxOrder) + ")")
      ->check(CLI::Range(1, attitude::kMaxOrder));
  pr->add_option("--terms", po.terms, "secular or full")->check(CLI::IsMember({"secular", "full"}));
  pr->add_option("--method", po.method, "Mean elements: newton or series")->check(CLI::IsMember({"newton", "series"}));
  pr->add_option("--periods", po.periods, "Orbital periods P (with --steps)")->check(CLI::PositiveNumber);
  pr->add_option("--steps", po.steps, "Samples t_k = k P T/K, k = 0..K")->check(CLI::Range(1, 100000000));
  pr->add_option("--times", po.times_file, "A file of times in seconds, one per line, instead");
  pr->add_option("--gm", po.gm, std::string(kGMHelp) + " (with --case)")->check(CLI::PositiveNumber);
  pr->add_option("--spin", po.spin, std::string(kSpinHelp) + " (with --case)")->check(CLI::IsMember({"axial", "total"}));
  pr->add_option("--out", po.out, "CSV file (default: standard output)");
  pr->footer(example({"propagate --case test1 --order 4 --periods 30 --steps 3000 --out test1.csv",
                      "propagate --state 0.1,0,0,0.5,1,0.6 --params 0.157,0.105,0.000426,-2.9e-7 --periods 1 --steps 10"}));
  pr->callback([&] { propagate(po, quiet); });

  cli::CompareCommand co;
  auto* cmp = app.add_subcommand("compare", "The paper's Section 4 experiments: the theory against a numerical integration");
  cmp->add_option("--case", co.options.case_name, "test1 or test2")->check(CLI::IsMember({"test1", "test2"}));
  cmp->add_option("--order", co.options.order, "Order N of the theory (1.." + std::to_string(attitude::kMaxOrder) + ")")
      ->check(CLI::Range(1, attitude::kMaxOrder));
  cmp->add_option("--orders", co.orders, "A..B: the maximum errors of the full theory for each order instead");
  cmp->add_option("--periods", co.options.periods, "Orbital periods to integrate")->check(CLI::PositiveNumber);
  cmp->add_option("--samples", co.options.samples, "Number of time steps of the output")->check(CLI::Range(1, 10000000));
  cmp->add_option("--gm", co.options.gm, kGMHelp)->check(CLI::PositiveNumber);
  cmp->add_option_function<std::string>(
         "--spin", [&](const std::string& s) { co.options.spin = attitude::parse_spin_rate(s); }, kSpinHelp)
      ->check(CLI::IsMember({"axial", "total"}));
  cmp->add_option("--reference", co.reference,
                  "Reference integration: auto (= extended: long double, split from the unperturbed rotation), "
                  "double, or quad (float128, the slow independent check)")
      ->check(CLI::IsMember({"auto", "double", "extended", "quad"}));
  cmp->add_option("--out", co.out, "Output directory")->required();
  cmp->footer(example({"compare --case test1 --order 4 --periods 30 --out /tmp/test1",
                       "compare --case test2 --order 6 --periods 1 --out /tmp/test2",
                       "compare --case test1 --orders 2..6 --periods 1 --out /tmp/sweep"}));
  cmp->callback([&] { cli::run_compare(co, quiet); });

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "deprit: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "deprit: " << e.what() << "\n";
    return 2;
  }
  return 0;
}
