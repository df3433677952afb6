// The deprit command line.
#include <CLI/CLI.hpp>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <cmath>
#include <cstdio>
#include <algorithm>
#include <cstdlib>
#include <malloc.h>
#include <csignal>
#include <unistd.h>
#include <charconv>
#include <numbers>
#include <optional>
#include <sstream>
#include <iostream>

#include "arguments.hpp"
#include "compare.hpp"
#include "deprit/emit/cpp.hpp"
#include "deprit/io/directory_lock.hpp"
#include "deprit/io/input_file.hpp"
#include "deprit/io/json.hpp"
#include "deprit/io/latex.hpp"
#include "deprit/io/output_file.hpp"
#include "deprit/io/text.hpp"
#include "deprit/model/attitude.hpp"
#include "deprit/model/cases.hpp"
#include "deprit/model/theory.hpp"
#include "deprit/model/theory_document.hpp"
#include "deprit/model/attitude_propagation.hpp"

namespace {
using namespace deprit;
using cli::finite_number;
using cli::number;
using cli::numbers_of;
using cli::read_times;
using cli::shortened;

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

// The double-averaged initial state of one of the paper's cases (Section 4).
void mean(const MeanOptions& o, bool quiet) {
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
  std::size_t max_theory_mb = kDefaultMaxTheoryBytes >> 20;
};

// The cap on a theory file, raised by --max-theory-mb.
InputLimit theory_limit(std::size_t mb) {
  return {mb > (SIZE_MAX >> 20) ? SIZE_MAX : mb << 20, "raise it with --max-theory-mb"};
}

// One series of a generated theory.
void show(const ShowOptions& o) {
  const SeriesDocument doc = read_series_file(o.theory, theory_limit(o.max_theory_mb));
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
  std::size_t max_theory_mb = kDefaultMaxTheoryBytes >> 20;
};

std::string shell_quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// The whole theory as a LaTeX document, and its PDF when pdflatex is installed.
void latex_document(const LatexOptions& o, bool quiet) {
  namespace fs = std::filesystem;
  const fs::path out = o.out.empty() ? fs::path(o.theory).replace_filename("theory.tex") : fs::path(o.out);
  const fs::path dir = out.has_parent_path() ? out.parent_path() : fs::path(".");
  const DirectoryLock lock(dir);
  remove_stale_temporaries(dir);
  const SeriesDocument doc = read_series_file(o.theory, theory_limit(o.max_theory_mb));
  attitude::DocumentOptions options;
  options.brief = o.brief;
  const std::string tex = attitude::theory_latex_document(doc, options);
  write_file_atomically(out, tex);
  if (!quiet) std::cerr << "deprit: wrote " << out.string() << "\n";
  if (o.no_pdf) return;
  if (!cli::on_path("pdflatex")) {
    if (o.strict) throw std::runtime_error("pdflatex is not installed (Debian: texlive-latex-base texlive-latex-extra)");
    std::cerr << "deprit: pdflatex not found, no PDF (Debian: texlive-latex-base texlive-latex-extra)\n";
    return;
  }
  // In a scratch directory of its own (mkdtemp: no name another user could take first), so
  // that only the PDF lands beside the .tex; a fixed SOURCE_DATE_EPOCH makes the PDF the
  // same bytes on every run.
  std::string scratch = (fs::temp_directory_path() / "deprit-latex-XXXXXX").string();
  if (!::mkdtemp(scratch.data())) throw_write_error(scratch, errno);
  const fs::path work = scratch;
  struct Remove {
    fs::path p;
    ~Remove() {
      std::error_code ignored;
      fs::remove_all(p, ignored);
    }
  } remove_work{work};
  write_file_atomically(work / "theory.tex", tex);
  const std::string command = "cd " + shell_quote(work.string()) +
                              " && SOURCE_DATE_EPOCH=0 FORCE_SOURCE_DATE=1 pdflatex -interaction=nonstopmode "
                              "-halt-on-error -no-shell-escape theory.tex >/dev/null 2>&1";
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
  if (ok) copy_file_atomically(work / "theory.pdf", pdf);
  const fs::path kept_log = work / "theory.log";
  fs::path failed_log = fs::path(out).replace_extension(".log");
  if (!ok && fs::exists(kept_log)) copy_file_atomically(kept_log, failed_log);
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
  check_andoyer(state, params);  // before the theory is built: bad input is reported alone
  std::vector<double> times;
  if (!o.times_file.empty()) {
    times = read_times(o.times_file);
  } else {
    const double period = 2 * std::numbers::pi / params.n;
    for (int k = 0; k <= o.steps; ++k) times.push_back(k * (o.periods * period) / o.steps);
    if (!std::all_of(times.begin(), times.end(), [](double t) { return std::isfinite(t); }))
      throw std::invalid_argument("--periods " + shortened(number(o.periods)) + " with n = " + shortened(number(params.n)) +
                                  " gives times beyond the range of double");
  }
  if (!o.out.empty() && std::filesystem::is_directory(o.out))
    throw std::invalid_argument("--out " + o.out + " is a directory; name the CSV file");
  // Opened before the theory is built, so that an unwritable --out is reported at once.
  std::optional<AtomicFile> file;
  if (!o.out.empty()) file.emplace(o.out);
  const attitude::Theory theory = attitude::build_theory(o.order, Gauge::zero_mean, progress_printer(quiet), true);
  const SeriesDocument doc{theory.symbols, attitude::named_series(theory)};
  using Interpreted = attitude::InterpretedTheory<double>;
  AttitudePropagator<double, Interpreted> p(Interpreted(doc), params, state,
                                            o.method == "series" ? MeanMethod::series : MeanMethod::newton);
  for (const auto& w : p.warnings()) std::cerr << "deprit: warning: " << w << "\n";
  const TheoryTerms terms = o.terms == "secular" ? TheoryTerms::secular : TheoryTerms::full;
  auto row = [&](double t) {
    const auto s = p.state(t, terms);
    return number(t) + ',' + number(s.ell) + ',' + number(s.mu) + ',' + number(s.nu) + ',' + number(s.L) + ',' +
           number(s.M) + ',' + number(s.N) + ',' + number(p.lambda(s, t)) + '\n';
  };
  // The first row before the first byte: a theory that fails at the epoch writes nothing.
  const std::string first = row(times.front());
  const std::string header = "t,ell,mu,nu,L,M,N,lambda\n";
  if (o.out.empty()) {
    std::cout << header << first;
    for (std::size_t k = 1; k < times.size(); ++k) {
      std::cout << row(times[k]);
      if (!std::cout) check_standard_output();  // stop at a full disk rather than compute on
    }
    return;
  }
  file->write(header);
  file->write(first);
  for (std::size_t k = 1; k < times.size(); ++k) file->write(row(times[k]));
  file->commit();
}

// A module directory is replaced whole, so it may hold only the emitter's files (those of
// any earlier module, whatever its unit count): anything else the user keeps there would
// be deleted with the old module.
void require_module_directory(const std::filesystem::path& cpp) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::exists(cpp, ec)) return;
  if (!fs::is_directory(cpp)) throw std::invalid_argument("--cpp-out " + cpp.string() + " is not a directory");
  for (const auto& entry : fs::directory_iterator(cpp)) {
    const std::string name = entry.path().filename().string();
    const bool ours = name == "theory.hpp" || (name.rfind("tables_", 0) == 0 && entry.path().extension() == ".cpp");
    if (!ours || !entry.is_regular_file())
      throw std::invalid_argument(cpp.string() + " holds " + shortened(name) +
                                  ", which is not an emitted file; the module directory is replaced whole, so name "
                                  "a new or module directory with --cpp-out");
  }
}

void generate(const GenerateOptions& o, bool quiet) {
  namespace fs = std::filesystem;
  const fs::path out(o.out);
  fs::path cpp = o.cpp_out.empty() ? out / "cpp" : fs::path(o.cpp_out);
  if (cpp.filename().empty()) cpp = cpp.parent_path();
  // Before the computation, which may take hours: a second run into the same directory, or
  // a module directory that is not ours, is refused at once.
  const DirectoryLock lock(out);
  remove_stale_temporaries(out);
  std::optional<DirectoryLock> module_lock;
  if (!o.no_cpp) {
    require_module_directory(cpp);
    const fs::path parent = cpp.has_parent_path() ? cpp.parent_path() : fs::path(".");
    fs::create_directories(parent);
    if (!fs::equivalent(parent, out)) {
      module_lock.emplace(parent);
      remove_stale_temporaries(parent);
    }
  }
  const attitude::Theory theory =
      attitude::build_theory(o.order, parse_gauge(o.gauge), progress_printer(quiet), !o.no_transforms);
  // The new module is complete on disk before theory.json is replaced, and swapped in just
  // after: a failure before the swap leaves the old theory and module together.
  std::optional<AtomicDirectory> module;
  if (!o.no_cpp) {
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
    module.emplace(cpp);
    for (const auto& f : emit_cpp(emitted, options)) module->write(f.name, f.text);
  }
  const std::string path = (out / "theory.json").string();
  write_series_file(path, SeriesDocument{theory.symbols, attitude::named_series(theory),
                                         {{"order", std::to_string(o.order)}, {"gauge", to_string(theory.gauge)}}});
  if (!quiet) std::cerr << "deprit: wrote " << path << "\n";
  if (!module) return;
  module->commit();
  if (!quiet) std::cerr << "deprit: wrote " << cpp.string() << "/\n";
}
}  // namespace

constexpr const char* kGMHelp = "Earth's GM in km^3/s^2 (default 398600.4415, the value of the paper's printed states)";
constexpr const char* kSpinHelp =
    "What 1 rotation per minute fixes: axial (M0 = C 2pi/60 s^-1, the paper's) or total (|omega| = 2pi/60 s^-1)";
namespace {
// CLI11's PositiveNumber lets NaN and infinity through, and its Range echoes the argument in
// full: these check the whole text and name the range in words.
CLI::Validator positive_finite() {
  return CLI::Validator(
      [](std::string& text) {
        const auto x = finite_number(text);
        return x && *x > 0 ? std::string() : std::string("must be a positive finite number");
      },
      "POSITIVE");
}

CLI::Validator integer_from(long long lo, long long hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) {
        long long v = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), v);
        const bool ok = ec == std::errc() && end == text.data() + text.size() && v >= lo && v <= hi;
        return ok ? std::string() : "must be an integer from " + std::to_string(lo) + " to " + std::to_string(hi);
      },
      "INT in " + std::to_string(lo) + ".." + std::to_string(hi));
}

// Every message is one short line: control characters become spaces, long runs of digits
// (a 5000-digit argument, DBL_MAX written out) are elided, and the whole is capped.
std::string one_short_line(std::string message) {
  // "--periods: must be …" (CLI11's form of our validators' words) reads "--periods must be …".
  // (No std::regex: GCC 12 misreports -Wmaybe-uninitialized in it under the sanitizers.)
  if (message.rfind("--", 0) == 0) {
    const std::size_t colon = message.find(": must ");
    if (colon != std::string::npos &&
        message.find_first_not_of("abcdefghijklmnopqrstuvwxyz-", 2) == colon)
      message.erase(colon, 1);
  }
  std::string out;
  for (std::size_t i = 0; i < message.size();) {
    std::size_t j = i;
    while (j < message.size() && message[j] >= '0' && message[j] <= '9') ++j;
    if (j - i > 20) {
      out.append(message, i, 8).append("...(").append(std::to_string(j - i)).append(" digits)");
      i = j;
      continue;
    }
    if (j > i) {
      out.append(message, i, j - i);
      i = j;
      continue;
    }
    const auto c = static_cast<unsigned char>(message[i++]);
    out += c < 0x20 || c == 0x7F ? ' ' : static_cast<char>(c);
  }
  while (!out.empty() && out.back() == ' ') out.pop_back();
  constexpr std::size_t kMax = 400;
  if (out.size() > kMax) {
    std::size_t cut = kMax;
    while (cut > 0 && (static_cast<unsigned char>(out[cut]) & 0xC0) == 0x80) --cut;  // whole code points
    out = out.substr(0, cut) + "...";
  }
  return out;
}
}  // namespace

constexpr const char* kGaugeHelp =
    "Generator gauge: zero-mean, or paper (the first transformation's generator that the printed (3.5) implies, "
    "docs/errata.md)";

int main(int argc, char** argv) {
  // A theory is built by thousands of products whose tables of up to hundreds of MB live
  // for one product each. glibc would return each to the system and take it back from
  // zeroed pages, a page fault per 4 KiB: keep freed memory in the process instead.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // Past ulimit -f a write must fail with EFBIG, reported like any full disk, instead of
  // the signal killing deprit with the output half-written.
  std::signal(SIGXFSZ, SIG_IGN);
  use_checked_standard_output();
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
      ->check(integer_from(1, attitude::kMaxOrder));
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
      ->check(integer_from(1, attitude::kMaxOrder));
  me->add_option("--gauge", mo.gauge, kGaugeHelp)
      ->check(CLI::IsMember({"zero-mean", "paper"}));
  me->add_option("--method", mo.method, "newton: invert the direct transformations; series: the inverse series")
      ->check(CLI::IsMember({"newton", "series"}));
  me->add_option("--gm", mo.gm, kGMHelp)->check(positive_finite());
  me->add_option("--spin", mo.spin, kSpinHelp)->check(CLI::IsMember({"axial", "total"}));
  me->add_flag("--json", mo.json, "Print a JSON object");
  me->footer(example({"mean --case test1 --json"}));
  me->callback([&] { mean(mo, quiet); });

  ShowOptions so;
  auto* sh = app.add_subcommand("show", "Print one series of a generated theory");
  sh->add_option("name", so.name, "Series name, e.g. n_mu, K2_4, T1_direct_mu")->required();
  sh->add_option("--theory", so.theory, "theory.json written by deprit generate")->required();
  sh->add_option("--format", so.format, "text, latex or json")->check(CLI::IsMember({"text", "latex", "json"}));
  sh->add_option("--max-theory-mb", so.max_theory_mb, "Refuse a theory file larger than this many MiB (default 1024)")
      ->check(integer_from(1, 1 << 30));
  sh->footer(example({"show n_mu --theory series/order-4/theory.json --format latex"}));
  sh->callback([&] { show(so); });

  LatexOptions lo;
  auto* lx = app.add_subcommand("latex", "The whole theory as a LaTeX document (and PDF, when pdflatex is installed)");
  lx->add_option("--theory", lo.theory, "theory.json written by deprit generate")->required();
  lx->add_option("--out", lo.out, "The .tex file (default: theory.tex beside theory.json); the PDF goes beside it");
  lx->add_flag("--brief", lo.brief, "Only (3.1), (3.5), (3.7) and (3.9): no generators or transformation equations");
  lx->add_flag("--no-pdf", lo.no_pdf, "Do not run pdflatex");
  lx->add_flag("--strict", lo.strict, "Fail when pdflatex is missing or reports overfull boxes");
  lx->add_option("--max-theory-mb", lo.max_theory_mb, "Refuse a theory file larger than this many MiB (default 1024)")
      ->check(integer_from(1, 1 << 30));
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
      ->check(integer_from(1, attitude::kMaxOrder));
  pr->add_option("--terms", po.terms, "secular or full")->check(CLI::IsMember({"secular", "full"}));
  pr->add_option("--method", po.method, "Mean elements: newton or series")->check(CLI::IsMember({"newton", "series"}));
  pr->add_option("--periods", po.periods, "Orbital periods P (with --steps)")->check(positive_finite());
  pr->add_option("--steps", po.steps, "Samples t_k = k P T/K, k = 0..K")->check(integer_from(1, 100000000));
  pr->add_option("--times", po.times_file, "A file of times in seconds, one per line, instead");
  pr->add_option("--gm", po.gm, std::string(kGMHelp) + " (with --case)")->check(positive_finite());
  pr->add_option("--spin", po.spin, std::string(kSpinHelp) + " (with --case)")->check(CLI::IsMember({"axial", "total"}));
  pr->add_option("--out", po.out, "CSV file (default: standard output)");
  pr->footer(example({"propagate --case test1 --order 4 --periods 30 --steps 3000 --out test1.csv",
                      "propagate --state 0.1,0,0,0.5,1,0.6 --params 0.157,0.105,0.000426,-2.9e-7 --periods 1 --steps 10"}));
  pr->callback([&] { propagate(po, quiet); });

  cli::CompareCommand co;
  auto* cmp = app.add_subcommand("compare", "The paper's Section 4 experiments: the theory against a numerical integration");
  cmp->add_option("--case", co.options.case_name, "test1 or test2")->check(CLI::IsMember({"test1", "test2"}));
  cmp->add_option("--order", co.options.order, "Order N of the theory (1.." + std::to_string(attitude::kMaxOrder) + ")")
      ->check(integer_from(1, attitude::kMaxOrder));
  cmp->add_option("--orders", co.orders, "A..B: the maximum errors of the full theory for each order instead");
  cmp->add_option("--periods", co.options.periods, "Orbital periods to integrate")->check(positive_finite());
  cmp->add_option("--samples", co.options.samples, "Number of time steps of the output")->check(integer_from(1, 10000000));
  cmp->add_option("--gm", co.options.gm, kGMHelp)->check(positive_finite());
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

  // CLI11 would say only "A subcommand is required" of `deprit frobnicate`.
  for (int i = 1; i < argc; ++i) {
    const std::string word = argv[i];
    if (word == "--quiet" || word == "-q") continue;
    if (word.rfind('-', 0) == 0) break;  // --help and the like: CLI11's to handle
    const auto subcommands = app.get_subcommands([](const CLI::App*) { return true; });
    if (std::none_of(subcommands.begin(), subcommands.end(), [&](const CLI::App* a) { return a->get_name() == word; })) {
      std::string names;
      for (const CLI::App* a : subcommands) names += (names.empty() ? "" : ", ") + a->get_name();
      std::cerr << "deprit: unknown subcommand '" << one_short_line(shortened(word)) << "' (the subcommands are " << names
                << ")\n";
      return 2;
    }
    break;
  }
  try {
    app.parse(argc, argv);
    check_standard_output();
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::cerr << "deprit: " << one_short_line(e.what()) << "\n";
    return 2;
  } catch (const std::bad_alloc&) {
    std::cerr << "deprit: out of memory\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "deprit: " << one_short_line(e.what()) << "\n";
    return 2;
  }
  return 0;
}
