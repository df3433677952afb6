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
#include "../model/cli/paper_commands.hpp"
#include "model_commands.hpp"
#include "deprit/emit/cpp.hpp"
#include "deprit/io/directory_lock.hpp"
#include "deprit/io/input_file.hpp"
#include "deprit/io/json.hpp"
#include "deprit/io/latex.hpp"
#include "deprit/io/model_file.hpp"
#include "deprit/io/output_file.hpp"
#include "deprit/io/text.hpp"
#include "deprit/model/attitude.hpp"
#include "deprit/model/documents.hpp"

namespace {
using namespace deprit;
using cli::finite_number;
using cli::number;
using cli::numbers_of;
using cli::read_times;
using cli::shortened;
using cli::finite_real;
using cli::integer_from;
using cli::positive_finite;

struct GenerateOptions {
  std::string model;  // a model file; none: the built-in attitude model
  int order = 4;
  std::string gauge = kZeroMeanGauge;
  std::string out;
  std::string cpp_out;  // default: OUT/cpp
  bool no_transforms = false;
  bool no_cpp = false;
};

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
    std::cout << series_latex_equation(doc, o.name, o.theory);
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
  // The document first (seconds, writing nothing), so that a bad theory is reported as
  // itself even while another run holds the directory.
  const SeriesDocument doc = read_series_file(o.theory, theory_limit(o.max_theory_mb));
  DocumentOptions options;
  options.brief = o.brief;
  const std::string tex = theory_latex_document(doc, options, o.theory);
  const DirectoryLock lock(dir);
  remove_stale_temporaries(dir);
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
  // Without --model, the paper's problem (models/attitude.toml, built in).
  const Problem problem = o.model.empty() ? attitude::problem() : read_model_file(o.model);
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
  const Theory theory = build_theory(problem, o.order, cli::stage_progress(problem, quiet), !o.no_transforms, o.gauge);
  // The new module is complete on disk before theory.json is replaced, and swapped in just
  // after: a failure before the swap leaves the old theory and module together.
  std::optional<AtomicDirectory> module;
  if (!o.no_cpp) {
    // The C++ module: the frequencies, every transformation equation, and the equations of
    // motion of the full problem (for a numerical integration to compare the theory with).
    std::vector<std::pair<std::string, Series>> emitted = theory.frequencies;
    emitted.insert(emitted.end(), theory.transformations.begin(), theory.transformations.end());
    emitted.insert(emitted.end(), theory.equations_of_motion.begin(), theory.equations_of_motion.end());
    CppModuleOptions options;
    options.banner = "deprit theory of the model " + problem.name + ", order " + std::to_string(o.order) + ", gauge " +
                     o.gauge + ".";
    module.emplace(cpp);
    for (const auto& f : emit_cpp(emitted, options)) module->write(f.name, f.text);
  }
  const std::string path = (out / "theory.json").string();
  // The model's text travels with the theory: `deprit latex` takes its notation from it.
  write_series_file(path, SeriesDocument{theory.symbols, named_series(theory),
                                         {{"order", std::to_string(o.order)}, {"gauge", o.gauge}, {"model", problem.text}}});
  if (!quiet) std::cerr << "deprit: wrote " << path << "\n";
  if (!module) return;
  module->commit();
  if (!quiet) std::cerr << "deprit: wrote " << cpp.string() << "/\n";
}
}  // namespace

namespace {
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

int main(int argc, char** argv) {
  // A theory is built by thousands of products whose tables of up to hundreds of MB live
  // for one product each. glibc would return each to the system and take it back from
  // zeroed pages, a page fault per 4 KiB: keep freed memory in the process instead.
  mallopt(M_MMAP_THRESHOLD, 32 << 20);  // glibc's largest
  mallopt(M_TRIM_THRESHOLD, 1 << 30);
  // Past ulimit -f a write must fail with EFBIG, reported like any full disk, instead of
  // the signal killing deprit with the output half-written.
  std::signal(SIGXFSZ, SIG_IGN);
  // A Ctrl-C or a kill during a long propagate --out leaves no temporary file behind.
  remove_temporaries_on_signals();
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

  GenerateOptions gen;
  auto* g = app.add_subcommand("generate", "Compute the double-averaged theory to a given order and write DIR/theory.json");
  g->add_option("--order", gen.order, "Order N of the theory (1.." + std::to_string(kMaxProblemOrder) + ")")
      ->check(integer_from(1, kMaxProblemOrder));
  g->add_option("--model", gen.model, "A model file (docs/models.md); default: the paper's, models/attitude.toml");
  g->add_option("--gauge", gen.gauge, std::string(cli::kPaperGaugeHelp) + "; with --model, the model's gauges");
  g->add_option("--out", gen.out, "Output directory")->required();
  g->add_option("--cpp-out", gen.cpp_out, "Directory of the emitted C++ module (default: OUT/cpp; replaced)");
  g->add_flag("--no-transforms", gen.no_transforms, "Normal form, generators and frequencies only");
  g->add_flag("--no-cpp", gen.no_cpp, "Write theory.json only, no C++ module");
  g->footer(example({"generate --order 6 --out order-6", "generate --order 12 --no-transforms --no-cpp --out order-12",
                      "generate --model models/duffing.toml --order 8 --out duffing-8"}));
  g->callback([&] { generate(gen, quiet); });

  cli::PaperCommands paper;
  paper.add_subcommands(app, quiet, example);

  ShowOptions so;
  auto* sh = app.add_subcommand("show", "Print one series of a generated theory");
  sh->add_option("name", so.name, "Series name, e.g. K2_4, n_<angle>, T1_direct_<coordinate> (docs/models.md)")->required();
  sh->add_option("--theory", so.theory, "theory.json written by deprit generate")->required();
  sh->add_option("--format", so.format, "text, latex or json")->check(CLI::IsMember({"text", "latex", "json"}));
  sh->add_option("--max-theory-mb", so.max_theory_mb, "Refuse a theory file larger than this many MiB (default 1024)")
      ->check(integer_from(1, 1 << 30));
  sh->footer(example({"show K2_4 --theory series/order-4/theory.json --format latex"}));
  sh->callback([&] { show(so); });

  LatexOptions lo;
  auto* lx = app.add_subcommand("latex", "The whole theory as a LaTeX document (and PDF, when pdflatex is installed)");
  lx->add_option("--theory", lo.theory, "theory.json written by deprit generate")->required();
  lx->add_option("--out", lo.out, "The .tex file (default: theory.tex beside theory.json); the PDF goes beside it");
  lx->add_flag("--brief", lo.brief, "Only the Hamiltonian, the normal forms and the frequencies ((3.1), (3.5), (3.7), (3.9) for the paper's problem)");
  lx->add_flag("--no-pdf", lo.no_pdf, "Do not run pdflatex");
  lx->add_flag("--strict", lo.strict, "Fail when pdflatex is missing or reports overfull boxes");
  lx->add_option("--max-theory-mb", lo.max_theory_mb, "Refuse a theory file larger than this many MiB (default 1024)")
      ->check(integer_from(1, 1 << 30));
  lx->footer(example({"latex --theory series/order-4/theory.json --out /tmp/order-4/theory.tex"}));
  lx->callback([&] { latex_document(lo, quiet); });

  cli::PropagateRequest po;
  cli::ModelPropagateOptions mp;
  auto* pr = app.add_subcommand("propagate",
                                "The osculating state along the theory, as CSV: t, the angles, the momenta (with --model), or "
                                "the paper's columns (docs/units.md)");
  auto* model_option = pr->add_option("--model", mp.model, "A model file (docs/models.md) instead of the paper's problem");
  pr->add_option("--order", po.order, "Order N of the theory (1.." + std::to_string(kMaxProblemOrder) + ")")
      ->check(integer_from(1, kMaxProblemOrder));
  pr->add_option("--state", po.state,
                 std::string("The osculating state at t = 0: with --model NAME=VALUE,... for every angle and momentum; "
                             "else ") + cli::kPaperStateHelp);
  pr->add_option("--params", po.params,
                 std::string("With --model NAME=VALUE,... for every parameter; else ") + cli::kPaperParamsHelp);
  pr->add_option("--gauge", mp.gauge, "With --model: the generator gauge (default zero-mean)");
  pr->add_option("--terms", po.terms, "secular or full")->check(CLI::IsMember({"secular", "full"}));
  pr->add_option("--method", po.method, "Mean elements: newton or series")->check(CLI::IsMember({"newton", "series"}));
  pr->add_option("--t-end", mp.t_end, "With --model: samples t_k = k T/K, k = 0..K (--steps K)")->check(finite_real());
  pr->add_option("--steps", po.steps, "Samples t_k = k T/K (--t-end T) or k P T/K (--periods P), k = 0..K")
      ->check(integer_from(1, 100000000));
  pr->add_option("--times", po.times_file, "A file of times, one per line, instead");
  for (CLI::Option* paper_only : paper.add_propagate_options(*pr)) model_option->excludes(paper_only);
  pr->add_option("--out", po.out, "CSV file (default: standard output)");
  pr->footer(example({"propagate --case test1 --order 4 --periods 30 --steps 3000 --out test1.csv",
                      "propagate --state 0.1,0,0,0.5,1,0.6 --params 0.157,0.105,0.000426,-2.9e-7 --periods 1 --steps 10",
                      "propagate --model models/pendulum.toml --order 12 --state theta=1.5707963267948966,J=0.08 "
                      "--t-end 200 --steps 400"}));
  pr->callback([&] {
    if (mp.model.empty()) return cli::propagate_paper(po, paper.propagate_options(), quiet);
    cli::propagate_model(po, mp, quiet);
  });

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
