#include "arguments.hpp"

#include <charconv>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <sstream>
#include <stdexcept>

#include "deprit/io/input_file.hpp"
#include "deprit/io/output_file.hpp"

namespace deprit::cli {

namespace {
constexpr std::size_t kMaxTimesBytes = std::size_t(256) << 20;
}  // namespace

std::string number(double v) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}

std::string shortened(std::string_view text) {
  if (text.size() <= 24) return std::string(text);
  return std::string(text.substr(0, 10)) + "..." + std::string(text.substr(text.size() - 6)) + " (" +
         std::to_string(text.size()) + " characters)";
}

std::optional<double> finite_number(std::string_view text) {
  double x = 0;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), x);
  if (ec != std::errc() || end != text.data() + text.size() || !std::isfinite(x)) return std::nullopt;
  return x;
}

std::vector<double> read_times(const std::string& path) {
  const std::string text = read_input_file(path, {kMaxTimesBytes});
  std::vector<double> times;
  std::size_t line_start = 0;
  for (std::size_t n = 1; line_start < text.size(); ++n) {
    std::size_t line_end = text.find('\n', line_start);
    if (line_end == std::string::npos) line_end = text.size();
    std::string_view line(text.data() + line_start, line_end - line_start);
    line_start = line_end + 1;
    const std::size_t first = line.find_first_not_of(" \t\r");
    if (first == std::string_view::npos) continue;
    line = line.substr(first, line.find_last_not_of(" \t\r") - first + 1);
    const auto t = finite_number(line);
    if (!t) throw std::invalid_argument(path + ":" + std::to_string(n) + ": expected a finite time in seconds, got '" +
                                        shortened(line) + "'");
    times.push_back(*t);
  }
  if (times.empty()) throw std::invalid_argument(path + " holds no times");
  return times;
}

std::vector<double> numbers_of(const std::string& text, std::size_t count, const char* what) {
  std::vector<double> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto x = finite_number(item);
    if (!x) throw std::invalid_argument(std::string(what) + ": '" + shortened(item) + "' is not a finite number");
    v.push_back(*x);
  }
  if (v.size() != count)
    throw std::invalid_argument(std::string(what) + " needs " + std::to_string(count) + " comma-separated numbers");
  return v;
}

std::vector<std::pair<std::string, double>> named_numbers(const std::string& text, const char* option) {
  std::vector<std::pair<std::string, double>> v;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const std::size_t eq = item.find('=');
    if (eq == std::string::npos || eq == 0)
      throw std::invalid_argument(std::string(option) + ": '" + shortened(item) + "' is not NAME=VALUE");
    std::string name = item.substr(0, eq);
    const auto x = finite_number(std::string_view(item).substr(eq + 1));
    if (!x) throw std::invalid_argument(std::string(option) + ": the value of '" + shortened(name) + "' is not a finite number");
    for (const auto& [seen, value] : v)
      if (seen == name) throw std::invalid_argument(std::string(option) + ": '" + shortened(name) + "' is given twice");
    v.emplace_back(std::move(name), *x);
  }
  if (v.empty()) throw std::invalid_argument(std::string(option) + " needs NAME=VALUE,...");
  return v;
}

CLI::Validator positive_finite() {
  return CLI::Validator(
      [](std::string& text) {
        const auto x = finite_number(text);
        return x && *x > 0 ? std::string() : std::string("must be a positive finite number");
      },
      "POSITIVE");
}

CLI::Validator finite_real() {
  return CLI::Validator(
      [](std::string& text) { return finite_number(text) ? std::string() : std::string("must be a finite number"); },
      "REAL");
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

bool on_path(const std::string& program) {
  return std::system(("command -v " + program + " >/dev/null 2>&1").c_str()) == 0;
}

void write_rows(const std::string& header, const std::vector<double>& times, const std::function<std::string(double)>& row,
                std::optional<AtomicFile>& file) {
  const std::string first = row(times.front());
  if (!file) {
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

}  // namespace deprit::cli
