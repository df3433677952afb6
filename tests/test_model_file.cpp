// The model-file reader: a valid model, and each kind of error at its file:line:column
// (the shipped models are tested in test_models.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <cmath>
#include <fstream>
#include <span>
#include <string>

#include "deprit/io/json.hpp"
#include "deprit/io/model_file.hpp"

namespace {
using namespace deprit;
namespace fs = std::filesystem;

// A small valid model, line by line, for the error tests to break.
const char* const kBase = R"(format = "deprit-model-1"
name = "test"
[symbols]
momenta = ["J", "K"]
parameters = ["beta"]
state_functions = ["c", "s"]
angles = ["theta", "phi"]
canonical_pairs = [["theta", "J"], ["phi", "K"]]
circle_pairs = [["c", "s"]]
[derivatives]
c = { K = "-s/K" }
s = { K = "c/K" }
[hamiltonian]
complete = true
H_0 = "J + K"
H_1 = "beta*J^2*sin(theta)^4 + c*K"
[gauges]
other = "phi_1 = even harmonics at zero"
[[plan]]
angle = "theta"
gauges = { other = { even_harmonics_at_zero = [1] } }
)";

class ModelFile : public ::testing::Test {
 protected:
  fs::path dir_;
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("deprit-test-model-file-" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "-" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string write(const std::string& text, const char* name = "model.toml") const {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }
  // The base model with line `line` (1-based) replaced; an empty replacement drops it.
  static std::string edit(int line, const std::string& replacement) {
    std::string out, text = kBase;
    int n = 1;
    std::size_t start = 0;
    while (start < text.size()) {
      const std::size_t end = text.find('\n', start);
      const std::string l = text.substr(start, end - start);
      if (n == line) {
        if (!replacement.empty()) out += replacement + "\n";
      } else {
        out += l + "\n";
      }
      start = end + 1;
      ++n;
    }
    return out;
  }
  // Expects a ParseError at path:line:column whose message contains `words`.
  void expect_error(const std::string& text, std::size_t line, std::size_t column, const std::string& words) const {
    const std::string path = write(text);
    try {
      read_model_file(path);
      ADD_FAILURE() << "no error; expected " << line << ":" << column << " " << words;
    } catch (const ParseError& e) {
      EXPECT_EQ(e.source(), path);
      EXPECT_EQ(e.line(), line) << e.what();
      EXPECT_EQ(e.column(), column) << e.what();
      EXPECT_NE(e.message().find(words), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()).rfind(path + ":" + std::to_string(line) + ":" + std::to_string(column) + ": ", 0), 0u)
          << e.what();
    }
  }
};

TEST_F(ModelFile, TheBaseModelReads) {
  const Problem p = read_model_file(write(kBase));
  EXPECT_EQ(p.name, "test");
  EXPECT_EQ(p.symbols->symbols(), (std::vector<std::string>{"J", "K", "beta", "c", "s"}));
  EXPECT_EQ(p.symbols->angles(), (std::vector<std::string>{"theta", "phi"}));
  EXPECT_EQ(p.hamiltonian.size(), 2u);
  EXPECT_EQ(p.gauges, (std::vector<std::string>{"zero-mean", "other"}));
  ASSERT_EQ(p.plan.size(), 1u);
  EXPECT_EQ(p.plan[0].gauge("other").even_harmonics_at_zero, std::vector<int>{1});
}

TEST_F(ModelFile, TomlSyntaxError) { expect_error(edit(5, "parameters = [\"beta\""), 6, 1, ""); }

// Found by tests/fuzz/fuzz_model_file: toml++ 3.3 reaches an unreachable point on some
// non-ASCII whitespace candidates (U+00F3), so the reader refuses non-ASCII text first.
TEST_F(ModelFile, NonAsciiIsRefusedAtItsPosition) {
  expect_error(edit(2, "name = \"test\"\n# caf\xc3\xb3 \xc3\xb3"), 3, 6, "non-ASCII byte");
}

TEST_F(ModelFile, UnknownKeys) {
  expect_error(edit(2, "name = \"test\"\ncolour = 3"), 3, 1, "unknown key 'colour' in the model");
  expect_error(edit(5, "parameter = [\"beta\"]"), 5, 1, "unknown key 'parameter' in [symbols]");
  expect_error(edit(16, "H_1 = \"0\"\nH1 = \"0\""), 17, 1, "unknown key 'H1' in [hamiltonian]");
  expect_error(edit(21, "gauges = { other = { even_harmonics = [1] } }"), 21, 22, "unknown key 'even_harmonics'");
}

TEST_F(ModelFile, FormatAndNames) {
  expect_error(edit(1, "format = \"deprit-model-2\""), 1, 10, "unknown format 'deprit-model-2'");
  expect_error(edit(1, ""), 1, 1, "missing key format");
  expect_error(edit(4, "momenta = [\"J\", \"2K\"]"), 4, 17, "'2K' is not a valid name");
  expect_error(edit(5, "parameters = [\"cos\"]"), 5, 15, "'cos' is not a valid name");
  expect_error(edit(5, "parameters = [\"J\"]"), 5, 15, "'J' is already declared as a momentum at line 4");
}

TEST_F(ModelFile, UnknownSymbolInAnExpression) {
  expect_error(edit(16, "H_1 = \"beta*J^2*sin(theta)^4 + c*Q\""), 16, 34, "unknown symbol 'Q'");
  // In a multi-line string, on the string's own lines.
  expect_error(edit(16, "H_1 = \"\"\"\nbeta*J^2\n  + zeta\"\"\""), 18, 5, "unknown symbol 'zeta'");
  // A literal string.
  expect_error(edit(16, "H_1 = 'beta + x'"), 16, 15, "unknown symbol 'x'");
}

TEST_F(ModelFile, MomentumWithoutItsAngle) {
  expect_error(edit(8, "canonical_pairs = [[\"theta\", \"J\"]]"), 4, 17, "the momentum 'K' has no angle");
  expect_error(edit(8, "canonical_pairs = [[\"theta\", \"J\"], [\"phi\", \"beta\"]]"), 8, 44,
               "'beta' is not a declared momentum");
  expect_error(edit(7, "angles = [\"theta\", \"phi\", \"psi\"]"), 7, 27, "the angle 'psi' has no momentum");
}

TEST_F(ModelFile, NonIntegerMultipleOfAnAngle) {
  expect_error(edit(16, "H_1 = \"beta*cos(theta/2)\""), 16, 17, "the multiple 1/2 of the angle 'theta' is not an integer");
  expect_error(edit(16, "H_1 = \"beta*theta\""), 16, 13, "the angle 'theta' is outside cos");
  expect_error(edit(16, "H_1 = \"cos(J)\""), 16, 12, "'J', which is not an angle");
}

TEST_F(ModelFile, DerivativeRuleThatContradictsACirclePair) {
  // c ∂c/∂K + s ∂s/∂K = c·s/K + s·c/K ≠ 0: reported at the later of the two rules.
  expect_error(edit(11, "c = { K = \"s/K\" }"), 12, 12, "the derivatives of (c, s) by 'K' contradict c^2 + s^2 = 1");
  // ∂s/∂K = 0 with ∂c/∂K = −s/K: at the s rule's entry for K.
  expect_error(edit(12, "s = { J = \"0\", K = \"0\" }"), 12, 21, "contradict");
  expect_error(edit(12, "s = { K = \"c/K*cos(phi)\" }"), 12, 12, "depends on the angle 'phi'");
  expect_error(edit(12, "s = { beta = \"c\" }"), 12, 7, "'beta' is not a declared momentum");
  expect_error(edit(12, ""), 6, 25, "the state function 's' has no derivative rule");
}

TEST_F(ModelFile, TheHamiltonian) {
  expect_error(edit(14, ""), 13, 1, "missing key complete");
  expect_error(edit(16, "H_2 = \"beta\""), 16, 7, "H_2 without H_1");
  expect_error(edit(14, "complete = 1"), 14, 12, "complete must be true or false");
}

TEST_F(ModelFile, ThePlan) {
  std::string no_plan = kBase;
  no_plan = no_plan.substr(0, no_plan.find("[[plan]]"));
  expect_error(no_plan, 1, 1, "the averaging plan names no angle");
  expect_error(edit(20, "angl = \"theta\""), 20, 1, "unknown key 'angl' in stage 1 of the plan");
  expect_error(edit(20, ""), 19, 1, "stage 1 of the plan names no angle");
  expect_error(edit(20, "angle = \"psi\""), 20, 9, "'psi' is not a declared angle");
  expect_error(std::string(kBase) + "[[plan]]\nangle = \"theta\"\n", 23, 9, "'theta' is already averaged by stage 1");
  expect_error(edit(21, "gauges = { paper = { even_harmonics_at_zero = [3] } }"), 21, 12,
               "the gauge 'paper' is not declared");
  expect_error(edit(21, "gauges = { other = { even_harmonics_at_zero = [0] } }"), 21, 48, "a generator index");
}

TEST_F(ModelFile, TheNotation) {
  expect_error(std::string(kBase) + "[latex]\nnames = { zeta = \"\\\\zeta\" }\n", 23, 11, "unknown symbol or angle 'zeta'");
  expect_error(std::string(kBase) + "[latex]\ncircle_angles = { s = \"i\" }\n", 23, 19, "not the cosine of a circle pair");
  expect_error(std::string(kBase) + "[latex]\nmax_primes = { J = -1 }\n", 23, 20, "max_primes must be between 0 and 30");
  expect_error(std::string(kBase) + "[latex]\nnames = { J = \"\\\\input{x}\" }\n", 23, 15, "is not a LaTeX name deprit accepts");
  EXPECT_NO_THROW(read_model_file(write(std::string(kBase) + "[latex]\nnames = { J = \"\\\\mathcal{J}_0\" }\n")));
}

// [values] after the derivative rules (line 13 on).
TEST_F(ModelFile, TheValuesOfTheStateFunctions) {
  const Problem p = read_model_file(write(edit(12, "s = { K = \"c/K\" }\n[values]\nc = \"1/K\"\ns = \"sqrt(1 - c^2)\"")));
  ASSERT_EQ(p.state_values.size(), 2u);
  const std::vector<double> at = {0, 2, 0.5, 0.5, 0};  // J, K, beta, c, s
  EXPECT_EQ(p.state_values[0](std::span<const double>(at)), 0.5);
  EXPECT_DOUBLE_EQ(p.state_values[1](std::span<const double>(at)), std::sqrt(0.75));
  EXPECT_TRUE(read_model_file(write(kBase)).state_values.empty());

  auto with = [&](const std::string& lines) { return edit(12, "s = { K = \"c/K\" }\n[values]\n" + lines); };
  expect_error(with("c = \"1/K\"\nx = \"1\""), 15, 1, "'x' is not a declared state function");
  expect_error(with("c = \"s\"\ns = \"1\""), 14, 6, "the value of 'c' uses 's'");
  expect_error(with("c = \"1/K\""), 13, 1, "no value for the state function 's'");
  expect_error(with("c = \"theta\"\ns = \"1\""), 14, 6, "unknown name 'theta'");
  expect_error(with("c = \"1/K +\"\ns = \"1\""), 14, 11, "expected a number, a name");
}

TEST_F(ModelFile, NewtonsChart) {
  // Lines 12-16: s's rule, [values] c = 1/K, s = sqrt(1 - c^2), [chart]; line 17 the entry.
  auto with = [&](const std::string& entry) {
    return edit(12, "s = { K = \"c/K\" }\n[values]\nc = \"1/K\"\ns = \"sqrt(1 - c^2)\"\n[chart]\n" + entry);
  };
  const Problem p = read_model_file(write(with("K = { coordinate = \"u\", value = \"acos(c)\", inverse = \"1/cos(u)\" }")));
  ASSERT_EQ(p.chart.size(), 1u);
  EXPECT_EQ(p.chart[0].momentum, "K");
  EXPECT_EQ(p.chart[0].name, "u");
  EXPECT_EQ(p.chart_names(), (std::vector<std::string>{"J", "K", "beta", "c", "s", "u"}));
  const std::vector<double> at = {0, 2, 0, 0.5, 0, 0};  // J, K, beta, c, s, u
  const double u = p.chart[0].value(std::span<const double>(at));
  EXPECT_DOUBLE_EQ(u, std::acos(0.5));
  const std::vector<double> back = {0, 0, 0, 0, 0, u};
  EXPECT_DOUBLE_EQ(p.chart[0].inverse(std::span<const double>(back)), 2);
  EXPECT_TRUE(read_model_file(write(kBase)).chart.empty());

  expect_error(with("theta = { coordinate = \"u\", value = \"1\", inverse = \"1\" }"), 17, 1,
               "'theta' is not a momentum");
  expect_error(with("K = { coordinate = \"beta\", value = \"1\", inverse = \"1\" }"), 17, 20,
               "'beta' is already a name of the model");
  expect_error(with("K = { coordinate = \"u\", value = \"1\" }"), 17, 5, "missing key inverse");
  expect_error(with("K = { coordinate = \"u\", value = \"1\", inverse = \"1\", step = 1 }"), 17, 53,
               "unknown key 'step'");
  expect_error(with("K = { coordinate = \"u\", value = \"u\", inverse = \"1\" }"), 17, 34,
               "the value of the chart coordinate 'u' uses 'u'");
  expect_error(with("K = { coordinate = \"u\", value = \"c\", inverse = \"K*u\" }"), 17, 49,
               "the inverse of the chart coordinate 'u' uses 'K'");
  expect_error(with("K = { coordinate = \"u\", value = \"c\", inverse = \"s/u\" }"), 17, 49,
               "the inverse of the chart coordinate 'u' uses 's'");
  expect_error(with("K = { coordinate = \"u\", value = \"acos(c\", inverse = \"1\" }"), 17, 40, "expected ')'");
  expect_error(edit(12, "s = { K = \"c/K\" }\n[chart]\nK = { coordinate = \"u\", value = \"c\", inverse = \"u\" }"), 13,
               1, "[chart] needs the state functions' [values]");
}

TEST_F(ModelFile, MissingFile) { EXPECT_THROW(read_model_file((dir_ / "absent.toml").string()), std::runtime_error); }

}  // namespace
