#include "compare.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <optional>
#include <sstream>
#include <stdexcept>
#include <unistd.h>

#include "deprit/io/directory_lock.hpp"
#include "deprit/io/output_file.hpp"

namespace deprit::cli {

namespace {
namespace fs = std::filesystem;

std::string num(double v) {
  char buffer[32];
  std::snprintf(buffer, sizeof buffer, "%.17g", v);
  return buffer;
}

void write_errors(const fs::path& path, const std::vector<ErrorSample>& e) {
  std::ostringstream f;
  f << "t,delta_mu,delta_nu,delta_lambda,rel_M,rel_L\n";
  for (const auto& x : e)
    f << num(x.t) << ',' << num(x.mu) << ',' << num(x.nu) << ',' << num(x.lambda) << ',' << num(x.M) << ',' << num(x.L)
      << '\n';
  write_file_atomically(path, f.str());
}

void write_numerical(const fs::path& path, const ComparisonResult& r) {
  std::ostringstream f;
  f << "t,ell,mu,nu,L,M,N\n";
  for (const auto& x : r.numerical) {
    for (std::size_t i = 0; i < x.size(); ++i) f << (i ? "," : "") << num(x[i]);
    f << '\n';
  }
  write_file_atomically(path, f.str());
}

// gnuplot writes the PNG under a scratch name; it is copied into place whole, so that a
// failed or killed gnuplot never leaves a truncated plot over a good one.
bool run_gnuplot(const fs::path& script, const std::string& text, const fs::path& scratch, const fs::path& png) {
  write_file_atomically(script, text);
  std::error_code ignored;
  const bool ok = std::system(("gnuplot '" + script.string() + "' 2>/dev/null").c_str()) == 0 && fs::exists(scratch);
  if (ok)
    copy_file_atomically(scratch, png);
  else
    std::cerr << "deprit: gnuplot failed on " << script.string() << "\n";
  fs::remove(scratch, ignored);
  return ok;
}

fs::path scratch_png(const fs::path& png) {
  std::string name = ".";  // appended: GCC 12 misreports -Wrestrict on a + chain
  name.append(png.stem().string()).append(".gnuplot.png.tmp-").append(std::to_string(::getpid())).append("-0");
  return png.parent_path() / name;
}

const char* type_name(Reference t) {
  switch (t) {
    case Reference::quad: return "quad (float128)";
    case Reference::extended: return "extended (long double, split from the unperturbed rotation)";
    default: return "double";
  }
}

std::string five(const std::array<double, 5>& v) {
  char line[200];
  std::snprintf(line, sizeof line, "mu %.3e, nu %.3e, lambda %.3e, M %.3e, L %.3e", v[0], v[1], v[2], v[3], v[4]);
  return line;
}

std::string run_text(const IntegrationRun& run) {
  char line[300];
  std::snprintf(line, sizeof line, "%s, tolerance %.0e, %.2g rad per step, %ld steps: K drift %.3e, N drift %.3e",
                type_name(run.type), run.tolerance, run.max_phase_per_step, run.steps, run.energy_drift, run.N_drift);
  return line;
}

// The reference, its own error bound, and the conservation of K (2.9) and N.
std::string reference_text(const ReferenceIntegration& r) {
  std::string s = "reference integration: " + run_text(r.run) + "\n";
  s += "  error bound (max |reference - check|): " + five(r.error_bound) + "\n";
  s += "  check: " + run_text(r.check) + "\n";
  if (r.has_double) {
    s += "  double integration: " + run_text(r.double_run) + "\n";
    s += "  double - reference (max): " + five(r.double_deviation) + "\n";
  }
  s += "  (K drift: max |K(t) - K(0)|/|K(0)| of the Hamiltonian (2.9); N drift: max |N(t) - N(0)|/N(0))\n";
  return s;
}

std::string five_json(const std::array<double, 5>& v) {
  return "{\"mu\": " + num(v[0]) + ", \"nu\": " + num(v[1]) + ", \"lambda\": " + num(v[2]) +
         ", \"rel_M\": " + num(v[3]) + ", \"rel_L\": " + num(v[4]) + "}";
}

std::string run_json(const IntegrationRun& run) {
  return std::string("{\"type\": \"") + to_string(run.type) + "\", \"tolerance\": " + num(run.tolerance) +
         ", \"max_phase_per_step\": " + num(run.max_phase_per_step) + ", \"steps\": " + std::to_string(run.steps) +
         ", \"K_relative_drift\": " + num(run.energy_drift) + ", \"N_relative_drift\": " + num(run.N_drift) + "}";
}

std::string reference_json(const ReferenceIntegration& r) {
  std::string s = "{\"type\": \"" + to_string(r.run.type) + "\", \"integration\": " + run_json(r.run) +
                  ",\n  \"check\": " + run_json(r.check) + ",\n  \"error_bound\": " + five_json(r.error_bound);
  if (r.has_double)
    s += ",\n  \"double\": " + run_json(r.double_run) + ",\n  \"double_deviation\": " + five_json(r.double_deviation);
  return s + "}";
}

// How far the full theory's largest error stands above the reference's own error bound,
// per angle (μ, ν, λ): where it is large, the error curves are the theory's.
std::array<double, 3> theory_over_bound(const ComparisonResult& r) {
  std::array<double, 3> q{};
  for (std::size_t i = 0; i < 3; ++i) q[i] = r.full_summary.max_abs[i] / r.reference.error_bound[i];
  return q;
}

// A ratio over a bound of 0 is infinite: null in JSON.
std::string finite_or_null(double v) { return std::isfinite(v) ? num(v) : "null"; }

std::string summary_text(const ComparisonResult& r) {
  const auto& o = r.options;
  std::string s = "deprit compare: " + o.case_name + ", order " + std::to_string(o.order) + ", " + num(o.periods) +
                  " orbital periods (" + num(r.orbital_period) + " s each), " + std::to_string(o.samples + 1) +
                  " samples, " + std::to_string(r.integration_steps) + " integration steps\n";
  s += "double-averaged initial state: ell'' = " + num(r.mean_elements[0]) + ", mu'' = " + num(r.mean_elements[1]) +
       ", nu'' = " + num(r.mean_elements[2]) + ", L'' = " + num(r.mean_elements[3]) + ", M' = " + num(r.mean_elements[4]) +
       ", N = " + num(r.mean_elements[5]) + "\n";
  s += "secular frequencies (rad/s): n_mu = " + num(r.frequencies[0]) + ", n_nu = " + num(r.frequencies[1]) +
       ", n_ell = " + num(r.frequencies[2]) + "\n";
  s += "analytical - numerical      max|d mu|    max|d nu|    max|d lambda|  max|dM/M|    max|dL/L|    "
       "drift mu/period  drift nu/period  drift lambda/period\n";
  for (int k = 0; k < 2; ++k) {
    const ErrorSummary& e = k == 0 ? r.secular_summary : r.full_summary;
    char line[400];
    std::snprintf(line, sizeof line, "%-26s %-12.3e %-12.3e %-14.3e %-12.3e %-12.3e %-16.3e %-16.3e %-16.3e\n",
                  k == 0 ? "secular terms only" : "full theory", e.max_abs[0], e.max_abs[1], e.max_abs[2], e.max_abs[3],
                  e.max_abs[4], e.drift_per_period[0], e.drift_per_period[1], e.drift_per_period[2]);
    s += line;
  }
  {
    const ErrorSummary& e = r.torque_free_summary;
    char line[400];
    std::snprintf(line, sizeof line, "%-26s %-12.3e %-12.3e %-14.3e %-12.3e %-12.3e %-16.3e %-16.3e %-16.3e\n",
                  "numerical - torque-free", e.max_abs[0], e.max_abs[1], e.max_abs[2], e.max_abs[3], e.max_abs[4],
                  e.drift_per_period[0], e.drift_per_period[1], e.drift_per_period[2]);
    s += line;
  }
  s += "(angles in rad, drifts in rad per orbital period; M and L relative; torque-free: mu'' + a1 M' t, "
       "nu'' - (a1 - a3) N t, lambda'' as in Figure 3)\n";
  s += reference_text(r.reference);
  const auto ratio = theory_over_bound(r);
  char line[300];
  std::snprintf(line, sizeof line,
                "full theory error / reference error bound: mu %.3g, nu %.3g, lambda %.3g (the plotted errors are the "
                "theory's where this is well above 1)\n",
                ratio[0], ratio[1], ratio[2]);
  s += line;
  return s;
}

std::string summary_json(const ComparisonResult& r) {
  auto block = [](const ErrorSummary& e) {
    return "{\"max_abs_mu\": " + num(e.max_abs[0]) + ", \"max_abs_nu\": " + num(e.max_abs[1]) +
           ", \"max_abs_lambda\": " + num(e.max_abs[2]) + ", \"max_rel_M\": " + num(e.max_abs[3]) +
           ", \"max_rel_L\": " + num(e.max_abs[4]) + ", \"drift_mu_per_period\": " + num(e.drift_per_period[0]) +
           ", \"drift_nu_per_period\": " + num(e.drift_per_period[1]) +
           ", \"drift_lambda_per_period\": " + num(e.drift_per_period[2]) + "}";
  };
  const auto& o = r.options;
  return "{\"case\": \"" + o.case_name + "\", \"order\": " + std::to_string(o.order) + ", \"periods\": " + num(o.periods) +
         ", \"samples\": " + std::to_string(o.samples + 1) + ", \"orbital_period_s\": " + num(r.orbital_period) +
         ",\n \"mean\": {\"ell\": " + num(r.mean_elements[0]) + ", \"mu\": " + num(r.mean_elements[1]) +
         ", \"nu\": " + num(r.mean_elements[2]) + ", \"L\": " + num(r.mean_elements[3]) +
         ", \"M\": " + num(r.mean_elements[4]) + ", \"N\": " + num(r.mean_elements[5]) + "},\n \"frequencies\": {\"n_mu\": " +
         num(r.frequencies[0]) + ", \"n_nu\": " + num(r.frequencies[1]) + ", \"n_ell\": " + num(r.frequencies[2]) +
         "},\n \"secular\": " + block(r.secular_summary) + ",\n \"full\": " + block(r.full_summary) +
         ",\n \"torque_free\": " + block(r.torque_free_summary) +
         ",\n \"reference\": " + reference_json(r.reference) + ",\n \"full_over_reference_bound\": {\"mu\": " +
         finite_or_null(theory_over_bound(r)[0]) + ", \"nu\": " + finite_or_null(theory_over_bound(r)[1]) +
         ", \"lambda\": " + finite_or_null(theory_over_bound(r)[2]) + "}}\n";
}


// Five stacked panels of one CSV of errors, like the paper's Figures 2 and 4.
void plot_errors(const fs::path& dir, const std::string& stem, const std::string& title, double period) {
  const fs::path script = dir / (stem + ".gp"), png = dir / (stem + ".png"), scratch = scratch_png(png);
  std::ostringstream g;
  g << "set terminal pngcairo size 1000,1300 font 'Sans,11'\nset output '" << scratch.string() << "'\n"
    << "set datafile separator ','\nset datafile columnheaders\nset key noenhanced\n"
    << "set multiplot layout 5,1 title '" << title << "'\n"
    << "set grid\nset format y '%.1e'\nset lmargin 14\n";
  const char* columns[] = {"2", "3", "4", "5", "6"};
  const char* labels[] = {"Δμ (rad)", "Δν (rad)", "Δλ (rad)", "δM (relative)", "δL (relative)"};
  for (int i = 0; i < 5; ++i) {
    g << "set ylabel '" << labels[i] << "'\n";
    if (i == 4) g << "set xlabel 'time (orbital periods)'\n";
    g << "plot '" << (dir / (stem + ".csv")).string() << "' using ($1/" << num(period) << "):" << columns[i]
      << " with lines lw 1 title '" << labels[i] << "'\n";
  }
  g << "unset multiplot\n";
  run_gnuplot(script, g.str(), scratch, png);
}

// Figure 3: the numerical solution against the torque-free rotation, with the least-squares
// line of λ − λ₀″ that shows its departure from zero.
void plot_torque_free(const fs::path& dir, const std::string& title, double period) {
  const fs::path script = dir / "torque_free.gp", csv = dir / "torque_free.csv", png = dir / "torque_free.png",
                 scratch = scratch_png(png);
  std::ostringstream g;
  g << "set terminal pngcairo size 1000,1000 font 'Sans,11'\nset output '" << scratch.string() << "'\n"
    << "set datafile separator ','\nset datafile columnheaders\nset key noenhanced\nset fit quiet\n"
    << "set fit logfile '/dev/null'\nset multiplot layout 3,1 title '" << title << "'\n"
    << "set grid\nset format y '%.1e'\nset lmargin 14\n";
  const char* columns[] = {"2", "3", "4"};
  const char* labels[] = {"μ - μ̃ (rad)", "ν - ν̃ (rad)", "λ - λ₀″ (rad)"};
  for (int i = 0; i < 3; ++i) {
    g << "set ylabel '" << labels[i] << "'\n";
    if (i == 2) {
      g << "set xlabel 'time (orbital periods)'\nf(x) = a*x + b\na = 0\nb = 0\nfit f(x) '" << csv.string()
        << "' using ($1/" << num(period) << "):4 via a, b\n"
        << "plot '" << csv.string() << "' using ($1/" << num(period) << "):4 with lines lw 1 title '" << labels[i]
        << "', f(x) with lines dt 2 lw 2 lc rgb 'black' title sprintf('linear fit: %.2e rad per period', a)\n";
    } else {
      g << "plot '" << csv.string() << "' using ($1/" << num(period) << "):" << columns[i] << " with lines lw 1 title '"
        << labels[i] << "'\n";
    }
  }
  g << "unset multiplot\n";
  run_gnuplot(script, g.str(), scratch, png);
}

void one_order(const CompareCommand& c, bool quiet) {
  if (!quiet) std::cerr << "deprit: theory of order " << c.options.order << ", integrating " << c.options.periods
                        << " periods of " << c.options.case_name << " (" << to_string(resolved_reference(c.options))
                        << " reference)...\n";
  const ComparisonResult r = compare_with_integration(c.options);
  const fs::path dir(c.out);
  write_errors(dir / "errors_secular.csv", r.secular);
  write_errors(dir / "errors_full.csv", r.full);
  write_numerical(dir / "numerical.csv", r);
  write_errors(dir / "torque_free.csv", r.torque_free);
  const std::string text = summary_text(r);
  write_file_atomically(dir / "summary.txt", text);
  write_file_atomically(dir / "summary.json", summary_json(r));
  std::cout << text;
  if (on_path("gnuplot")) {
    const std::string what = c.options.case_name + ", order " + std::to_string(c.options.order) + ": analytical - numerical";
    plot_errors(dir, "errors_secular", what + " (secular terms only)", r.orbital_period);
    plot_errors(dir, "errors_full", what + " (full theory)", r.orbital_period);
    plot_torque_free(dir, c.options.case_name + ": numerical integration - torque-free rotation", r.orbital_period);
    std::cout << "plots: " << (dir / "errors_secular.png").string() << ", " << (dir / "errors_full.png").string() << ", "
              << (dir / "torque_free.png").string() << "\n";
  } else {
    std::cout << "plots: skipped (gnuplot not installed; apt-get install gnuplot-nox)\n";
  }
}

struct OrderRange {
  int first = 0, last = 0;
};
OrderRange parse_orders(const std::string& orders) {
  OrderRange r;
  char dots[3] = {0, 0, 0};
  if (std::sscanf(orders.c_str(), "%d%2[.]%d", &r.first, dots, &r.last) != 3 || std::string(dots) != ".." ||
      r.first < 1 || r.last < r.first || r.last > 30)
    throw std::invalid_argument("--orders expects A..B with 1 <= A <= B <= 30, got '" + orders + "'");
  return r;
}

void order_sweep(const CompareCommand& c, OrderRange orders, bool quiet) {
  const fs::path dir(c.out);
  std::ostringstream csv;
  csv << "order,max_abs_mu,max_abs_nu,max_abs_lambda,max_rel_M,max_rel_L\n";
  std::string table = "order   max|d mu|    max|d nu|    max|d lambda|  max|dM/M|    max|dL/L|   (full theory, " +
                      c.options.case_name + ", " + num(c.options.periods) + " periods)\n";
  // The equations of motion are those of (2.9) whatever the order: one reference for all.
  if (!quiet) std::cerr << "deprit: integrating " << c.options.periods << " periods of " << c.options.case_name << " ("
                        << to_string(resolved_reference(c.options)) << " reference)...\n";
  const ReferenceIntegration reference = integrate_reference(c.options);
  for (int order = orders.first; order <= orders.last; ++order) {
    CompareCommand one = c;
    one.options.order = order;
    if (!quiet) std::cerr << "deprit: order " << order << "...\n";
    const ComparisonResult r = compare_with_reference(one.options, reference);
    const auto& e = r.full_summary.max_abs;
    csv << order << ',' << num(e[0]) << ',' << num(e[1]) << ',' << num(e[2]) << ',' << num(e[3]) << ',' << num(e[4]) << '\n';
    char line[200];
    std::snprintf(line, sizeof line, "%-7d %-12.3e %-12.3e %-14.3e %-12.3e %-12.3e\n", order, e[0], e[1], e[2], e[3], e[4]);
    table += line;
  }
  write_file_atomically(dir / "orders.csv", csv.str());
  table += reference_text(reference);
  write_file_atomically(dir / "orders.txt", table);
  std::cout << table;
  if (on_path("gnuplot")) {
    const fs::path png = dir / "orders.png", scratch = scratch_png(png);
    std::ostringstream g;
    g << "set terminal pngcairo size 900,600 font 'Sans,11'\nset output '" << scratch.string() << "'\n"
      << "set datafile separator ','\nset datafile columnheaders\nset key noenhanced\nset logscale y\nset grid\n"
      << "set format y '%.0e'\nset xtics 1\n"
      << "set title 'Maximum error of the full theory against the order (" << c.options.case_name << ", "
      << num(c.options.periods) << " periods)'\nset xlabel 'order of the theory'\nset ylabel 'max |analytical - numerical|'\n"
      << "plot for [i=2:6] '" << (dir / "orders.csv").string() << "' using 1:i with linespoints lw 2 title "
      << "columnheader(i)\n";
    if (run_gnuplot(dir / "orders.gp", g.str(), scratch, png)) std::cout << "plot: " << png.string() << "\n";
  }
}
}  // namespace

void run_compare(const CompareCommand& command, bool quiet) {
  CompareCommand c = command;
  c.options.reference = parse_reference(c.reference);
  const std::optional<OrderRange> orders = c.orders.empty() ? std::nullopt : std::optional(parse_orders(c.orders));
  // After the arguments are known good (a bad one is reported as itself, not as another run's
  // lock) and before the integration, which may take minutes: one writer per output directory.
  const DirectoryLock lock(c.out);
  remove_stale_temporaries(c.out);
  if (!orders)
    one_order(c, quiet);
  else
    order_sweep(c, *orders, quiet);
}

}  // namespace deprit::cli
