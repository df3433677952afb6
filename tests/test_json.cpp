#include "deprit/io/json.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "deprit/model/attitude.hpp"
#include "random_series.hpp"

namespace deprit {
namespace {

using testing::RandomSeries;
using testing::RandomSeriesOptions;

Series term(const SymbolSetPtr& s, const Rational& c, std::vector<int> e, bool is_sin, std::vector<int> m) {
  TermSpec t{c, std::move(e), is_sin, std::move(m)};
  return Series(s, std::span<const TermSpec>(&t, 1));
}

// The outcome of reading `text`: "ok", "parse error" or a description of anything else.
std::string outcome(std::string_view text) {
  try {
    read_series_json(text);
    return "ok";
  } catch (const ParseError&) {
    return "parse error";
  } catch (const std::exception& e) {
    return std::string("unexpected exception: ") + e.what();
  } catch (...) {
    return "unexpected non-standard exception";
  }
}

// --- Exact output ---------------------------------------------------------------------

TEST(JsonWrite, ExactOutputOfATinySeries) {
  auto s = SymbolSet::make({"x", "y"}, {"t"});
  // Built in scrambled order and with a non-canonical sine, so the canonical order and
  // sign are the writer's doing.
  Series f = term(s, Rational(3), {0, 1}, true, {-2}) + term(s, Rational(1, 2), {2, 0}, false, {1}) +
             term(s, Rational(1), {0, 1}, false, {-1}) + Series::constant(s, Rational(5)) +
             term(s, Rational(-7, 3), {-1, 0}, false, {1});
  SeriesDocument doc{s, {{"f", f}, {"g", Series(s)}}};
  const std::string expected =
      "{\n"
      "  \"format\": \"deprit-series-1\",\n"
      "  \"symbols\": [\"x\", \"y\"],\n"
      "  \"angles\": [\"t\"],\n"
      "  \"circle_pairs\": [],\n"
      "  \"series\": {\n"
      "    \"f\": [\n"
      "      [\"5\", [0, 0], \"cos\", [0]],\n"
      "      [\"-7/3\", [-1, 0], \"cos\", [1]],\n"
      "      [\"1\", [0, 1], \"cos\", [1]],\n"
      "      [\"1/2\", [2, 0], \"cos\", [1]],\n"
      "      [\"-3\", [0, 1], \"sin\", [2]]\n"
      "    ],\n"
      "    \"g\": []\n"
      "  }\n"
      "}\n";
  EXPECT_EQ(write_series_json(doc), expected);
}

TEST(JsonWrite, ExactOutputWithCirclePairsEscapesAndNoAngles) {
  auto s = SymbolSet::make({"c", "s", "a_b"}, {}, {{"c", "s"}});
  // s^2 is written in the normal form 1 - c^2.
  Series h = Series::symbol(s, "s", 2);
  SeriesDocument doc{s, {{"h\n\x01", h}}};
  const std::string expected =
      "{\n"
      "  \"format\": \"deprit-series-1\",\n"
      "  \"symbols\": [\"c\", \"s\", \"a_b\"],\n"
      "  \"angles\": [],\n"
      "  \"circle_pairs\": [[\"c\", \"s\"]],\n"
      "  \"series\": {\n"
      "    \"h\\n\\u0001\": [\n"
      "      [\"1\", [0, 0, 0], \"cos\", []],\n"
      "      [\"-1\", [2, 0, 0], \"cos\", []]\n"
      "    ]\n"
      "  }\n"
      "}\n";
  EXPECT_EQ(write_series_json(doc), expected);
}

TEST(JsonWrite, QuotedStringsEscapeWhatJsonRequires) {
  EXPECT_EQ(json_quoted("n/(a1 M) = 0.2"), "\"n/(a1 M) = 0.2\"");
  EXPECT_EQ(json_quoted("a \"b\" \\ c\n\t\x01"), "\"a \\\"b\\\" \\\\ c\\n\\t\\u0001\"");
}

TEST(JsonWrite, ExactOutputOfAnEmptyDocument) {
  SeriesDocument doc{SymbolSet::make({}, {}), {}};
  EXPECT_EQ(write_series_json(doc),
            "{\n  \"format\": \"deprit-series-1\",\n  \"symbols\": [],\n  \"angles\": [],\n"
            "  \"circle_pairs\": [],\n  \"series\": {}\n}\n");
}

TEST(JsonWrite, PropertiesAreAnObjectOfStringsBeforeTheSeries) {
  SeriesDocument doc{SymbolSet::make({}, {}), {}, {{"order", "12"}, {"gauge", "paper"}, {"note", "a \"b\"\n\u00e9"}}};
  EXPECT_EQ(write_series_json(doc),
            "{\n  \"format\": \"deprit-series-1\",\n  \"symbols\": [],\n  \"angles\": [],\n"
            "  \"circle_pairs\": [],\n  \"properties\": {\"order\": \"12\", \"gauge\": \"paper\", "
            "\"note\": \"a \\\"b\\\"\\n\u00e9\"},\n  \"series\": {}\n}\n");
  const SeriesDocument back = read_series_json(write_series_json(doc));
  EXPECT_EQ(back.properties, doc.properties);  // in order, escapes undone
  EXPECT_TRUE(read_series_json(write_series_json(SeriesDocument{SymbolSet::make({}, {}), {}})).properties.empty());
  EXPECT_THROW(write_series_json(SeriesDocument{SymbolSet::make({}, {}), {}, {{"a", "1"}, {"a", "2"}}}),
               std::invalid_argument);
  EXPECT_THROW(write_series_json(SeriesDocument{SymbolSet::make({}, {}), {}, {{"a", "bad\xff"}}}), std::invalid_argument);
  EXPECT_THROW(write_series_json(SeriesDocument{SymbolSet::make({}, {}), {}, {{"bad\xff", "1"}}}), std::invalid_argument);
}

TEST(JsonWrite, RejectsDocumentsItCouldNotReadBack) {
  auto s = SymbolSet::make({"x"}, {"t"});
  auto other = SymbolSet::make({"y"}, {"t"});
  EXPECT_THROW(write_series_json(SeriesDocument{nullptr, {}}), std::invalid_argument);
  EXPECT_THROW(write_series_json(SeriesDocument{s, {{"f", Series::symbol(other, "y")}}}), std::invalid_argument);
  EXPECT_THROW(write_series_json(SeriesDocument{s, {{"f", Series(s)}, {"f", Series(s)}}}), std::invalid_argument);
  EXPECT_THROW(write_series_json(SeriesDocument{s, {{"bad\xff", Series(s)}}}), std::invalid_argument);
  // An equal symbol set that is a different object is shared in the mathematical sense.
  auto same = SymbolSet::make({"x"}, {"t"});
  EXPECT_NO_THROW(write_series_json(SeriesDocument{s, {{"f", Series::symbol(same, "x")}}}));
}

// --- Reading a hand-written document ---------------------------------------------------

TEST(JsonRead, HandWrittenDocument) {
  // Keys out of order, an unknown key, CRLF line ends, a non-reduced fraction, a repeated
  // key, non-canonical trig signs, sin(0), a zero coefficient and an unreduced circle
  // monomial.
  const std::string text =
      "{\r\n"
      "  \"series\": {\r\n"
      "    \"A\": [\r\n"
      "      [\"2/4\", [1, 0, 0, 0], \"cos\", [1, -1]],\r\n"
      "      [\"1/4\", [1, 0, 0, 0], \"cos\", [-1, 1]],\r\n"
      "      [\"3\", [0, 2, 0, 0], \"sin\", [0, -2]],\r\n"
      "      [\"5\", [0, 0, 0, 0], \"sin\", [0, 0]],\r\n"
      "      [\"-0\", [0, 1, 0, 0], \"cos\", [0, 0]]\r\n"
      "    ],\r\n"
      "    \"B\":[[\"-1\",[0,0,0,2],\"cos\",[0,0]]],\r\n"
      "    \"Empty\": [],\r\n"
      "    \"Big\": [[\"-123456789012345678901234567890/7\", [0, 0, 1, -3], \"sin\", [0, 1]]]\r\n"
      "  },\r\n"
      "  \"produced_by\": {\"tool\": [1, 2.5e3, null, true, false, \"\\u00e9\\ud83d\\ude00\"]},\r\n"
      "  \"circle_pairs\": [[\"c\", \"s\"]],\r\n"
      "  \"angles\": [\"u\", \"v\"],\r\n"
      "  \"symbols\": [\"x\", \"y\", \"c\", \"s\"],\r\n"
      "  \"format\": \"deprit-series-1\"\r\n"
      "}\r\n";
  const SeriesDocument doc = read_series_json(text, "hand.json");

  auto s = SymbolSet::make({"x", "y", "c", "s"}, {"u", "v"}, {{"c", "s"}});
  ASSERT_TRUE(doc.symbols);
  EXPECT_EQ(*doc.symbols, *s);
  ASSERT_EQ(doc.series.size(), 4u);
  EXPECT_EQ(doc.series[0].first, "A");
  EXPECT_EQ(doc.series[1].first, "B");
  EXPECT_EQ(doc.series[2].first, "Empty");
  EXPECT_EQ(doc.series[3].first, "Big");

  const Series x = Series::symbol(s, "x"), y = Series::symbol(s, "y"), c = Series::symbol(s, "c");
  const int u_minus_v[] = {1, -1}, two_v[] = {0, 2}, v[] = {0, 1};
  const Series A = Rational(3, 4) * x * Series::cosine(s, u_minus_v) - Rational(3) * y * y * Series::sine(s, two_v);
  const Series B = c * c - Series::constant(s, Rational(1));
  const Series Big = Rational(Rational::parse("-123456789012345678901234567890/7")) * c *
                     Series::symbol(s, "s", -3) * Series::sine(s, v);
  EXPECT_EQ(doc.series[0].second, A);
  EXPECT_EQ(doc.series[0].second.size(), 2u);
  EXPECT_EQ(doc.series[1].second, B);
  EXPECT_TRUE(doc.series[2].second.is_zero());
  EXPECT_EQ(doc.series[3].second, Big);
  EXPECT_FALSE(Big.terms()[0].coef.is_small());

  ASSERT_NE(doc.find("B"), nullptr);
  EXPECT_EQ(*doc.find("B"), B);
  EXPECT_EQ(doc.find("nope"), nullptr);
  for (const auto& [name, f] : doc.series) EXPECT_EQ(f.symbols(), doc.symbols) << name;
}

TEST(JsonRead, CirclePairsAreOptionalAndBomIsSkipped) {
  const SeriesDocument doc = read_series_json(
      "\xEF\xBB\xBF{\"format\": \"deprit-series-1\", \"symbols\": [\"c\", \"s\"], \"angles\": [],"
      " \"series\": {\"f\": [[\"1\", [0, 2], \"cos\", []]]}}");
  EXPECT_TRUE(doc.symbols->circle_pairs().empty());
  // Without the pair, s^2 is just s^2.
  EXPECT_EQ(*doc.find("f"), Series::symbol(doc.symbols, "s", 2));
}

// Series names are arbitrary strings: the escapes and the non-ASCII code points reach them.
TEST(JsonRead, NonAsciiNamesAndEscapes) {
  const SeriesDocument doc = read_series_json(
      "{\"format\": \"deprit-series-1\", \"symbols\": [\"\\u0078\"], \"angles\": [],"
      " \"series\": {\"\\u03b8\": [], \"\xCF\x86\": [], \"a\\/b\\\"\\\\\\t\": [], \"\\ud834\\udd1e\": []}}");
  EXPECT_EQ(doc.symbols->symbols(), (std::vector<std::string>{"x"}));
  ASSERT_EQ(doc.series.size(), 4u);
  EXPECT_EQ(doc.series[0].first, "\xCE\xB8");
  EXPECT_EQ(doc.series[1].first, "\xCF\x86");
  EXPECT_EQ(doc.series[2].first, "a/b\"\\\t");
  EXPECT_EQ(doc.series[3].first, "\xF0\x9D\x84\x9E");
}

// Symbol and angle names are identifiers: they reach LaTeX, C++ and messages, so markup
// such as \input{/etc/hostname} or an unbalanced brace is refused at the name.
TEST(JsonRead, SymbolAndAngleNamesMustBeIdentifiers) {
  auto message = [](const std::string& symbols, const std::string& angles) {
    try {
      read_series_json("{\"format\": \"deprit-series-1\", \"symbols\": " + symbols + ", \"angles\": " + angles +
                       ", \"series\": {}}");
    } catch (const ParseError& e) {
      return std::to_string(e.column()) + ": " + e.message();
    }
    return std::string("accepted");
  };
  const std::string rule = " is not an identifier (a letter, then letters, digits or '_', at most 32 characters)";
  EXPECT_EQ(message(R"(["M", "\\input{/etc/hostname}"])", "[]"), "48: symbol name \"\\\\input{/etc/hostname}\"" + rule);
  EXPECT_EQ(message(R"(["a{b"])", "[]"), "43: symbol name \"a{b\"" + rule);
  EXPECT_EQ(message("[]", R"(["nu}"])"), "57: angle name \"nu}\"" + rule);
  EXPECT_EQ(message(R"(["1x"])", "[]"), "43: symbol name \"1x\"" + rule);
  EXPECT_EQ(message(R"(["_x"])", "[]"), "43: symbol name \"_x\"" + rule);
  EXPECT_EQ(message(R"(["a b"])", "[]"), "43: symbol name \"a b\"" + rule);
  EXPECT_EQ(message("[\"" + std::string(33, 'a') + "\"]", "[]"), "43: symbol name \"" + std::string(33, 'a') + "\"" + rule);
  EXPECT_EQ(message("[\"" + std::string(32, 'a') + "\", \"a1_B\"]", "[\"ell\"]"), "accepted");
  EXPECT_TRUE(is_identifier("kappa"));
  EXPECT_FALSE(is_identifier(""));
  EXPECT_FALSE(is_identifier("\xCE\xB8"));
}

TEST(JsonWrite, RefusesNamesTheReaderWouldRefuse) {
  auto s = SymbolSet::make({"\\input{/etc/hostname}"}, {});
  EXPECT_THROW(write_series_json(SeriesDocument{s, {}}), std::invalid_argument);
  EXPECT_THROW(write_series_json(SeriesDocument{SymbolSet::make({"x"}, {"a}"}), {}}), std::invalid_argument);
}

// sI^60 sJ^60 is 961 terms of the normal form in 60 bytes: half a megabyte of such terms
// once took 1.3 GB and 28 s. Refused before a term is built; a modest expansion is fine.
TEST(JsonRead, ExpansionByTheNormalFormStaysInProportion) {
  auto document = [](int power, int count) {
    std::string terms;
    for (int k = 0; k < count; ++k) {
      if (k) terms += ", ";
      terms += "[\"1\", [" + std::to_string(k % 200 - 100) + ", 0, " + std::to_string(power) + ", 0, " +
               std::to_string(power) + "], \"cos\", [" + std::to_string(k / 200) + "]]";
    }
    return "{\"format\": \"deprit-series-1\", \"symbols\": [\"M\", \"cI\", \"sI\", \"cJ\", \"sJ\"], \"angles\": [\"t\"], "
           "\"circle_pairs\": [[\"cI\", \"sI\"], [\"cJ\", \"sJ\"]], \"series\": {\"f\": [" + terms + "]}}";
  };
  try {
    read_series_json(document(60, 10000));
    FAIL() << "accepted";
  } catch (const ParseError& e) {
    EXPECT_NE(e.message().find("expand to more than 16 terms per term written"), std::string::npos) << e.message();
  }
  EXPECT_EQ(read_series_json(document(2, 1000)).find("f")->size(), 4000u);  // (1 - cI^2)(1 - cJ^2)
}

// A number in a message is shortened: a hostile file must not make a 5000-character line.
TEST(JsonRead, LongNumbersAreShortenedInMessages) {
  const std::string digits(5000, '9');
  try {
    read_series_json("{\"format\": \"deprit-series-1\", \"symbols\": [\"x\"], \"angles\": [], \"series\": {\"f\": [[\"1\", [" +
                     digits + "], \"cos\", []]]}}");
    FAIL() << "accepted";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.message(), "exponent 9999999999999999...9999 (5000 characters) outside [-127, 127]");
  }
}

// --- Round trips ----------------------------------------------------------------------

void expect_round_trip(const SeriesDocument& doc) {
  const std::string text = write_series_json(doc);
  const SeriesDocument back = read_series_json(text);
  ASSERT_EQ(*back.symbols, *doc.symbols);
  ASSERT_EQ(back.series.size(), doc.series.size());
  for (std::size_t i = 0; i < doc.series.size(); ++i) {
    EXPECT_EQ(back.series[i].first, doc.series[i].first);
    EXPECT_EQ(back.series[i].second, doc.series[i].second) << doc.series[i].first;
  }
  EXPECT_EQ(write_series_json(back), text);
}

TEST(JsonRoundTrip, RandomAttitudeSeries) {
  const Rational huge = Rational::parse("98765432109876543210987654321/1234567890123456789");
  for (unsigned seed = 0; seed < 150; ++seed) {
    RandomSeries gen(seed);
    RandomSeriesOptions small, wide;
    small.terms = 1 + static_cast<int>(seed % 5);
    wide.terms = 40;
    wide.max_exponent = 40;
    wide.max_multiplier = 60;
    wide.max_coef = 1000000;
    SeriesDocument doc{gen.symbols(), {}};
    doc.series.emplace_back("small", gen(small));
    doc.series.emplace_back("wide", gen(wide));
    doc.series.emplace_back("zero", Series(gen.symbols()));
    doc.series.emplace_back("huge coefficients", gen() * huge);
    doc.series.emplace_back("product", gen(small) * gen(small));
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_round_trip(doc);
  }
}

TEST(JsonRoundTrip, FullSizeSymbolSetWithExtremeDigits) {
  std::vector<std::string> symbols, angles;
  // Names appended piecewise: GCC 12 misreports -Wrestrict on a + chain of strings.
  for (std::size_t i = 0; i < kMaxSymbols; ++i) {
    std::string name = "x";
    name += std::to_string(i);
    if (i % 3 == 0) name += "_Long_name_of_32_characters";  // the longest identifier
    symbols.push_back(name.substr(0, kMaxNameLength));
  }
  for (std::size_t j = 0; j < kMaxAngles; ++j) {
    std::string name = "q_";
    name += std::to_string(j);
    angles.push_back(std::move(name));
  }
  auto s = SymbolSet::make(symbols, angles, {{"x1", "x2"}, {"x4", "x5"}});
  for (unsigned seed = 0; seed < 40; ++seed) {
    RandomSeries gen(1000 + seed, s);
    RandomSeriesOptions o;
    o.terms = 30;
    o.max_exponent = kDigitMax;
    o.max_multiplier = kDigitMax;
    o.max_circle_power = 1;
    SeriesDocument doc{s, {{"f", gen(o)}, {"g", gen()}}};
    SCOPED_TRACE("seed " + std::to_string(seed));
    expect_round_trip(doc);
  }
}

TEST(JsonRoundTrip, AttitudeHamiltonian) {
  auto s = attitude::symbol_set();
  const auto h = attitude::ordered_hamiltonian(s);
  SeriesDocument doc{s, {{"H_0", h[0]}, {"H_1", h[1]}, {"H_2", h[2]}}};
  expect_round_trip(doc);
  const std::string text = write_series_json(doc);
  EXPECT_NE(text.find("\"circle_pairs\": [[\"cI\", \"sI\"], [\"cJ\", \"sJ\"]],\n"), std::string::npos);
  EXPECT_NE(text.find("\"H_1\": [\n      [\"-1\", [1, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0], \"cos\", [0, 0, 0]]\n    ],"),
            std::string::npos)
      << text;
}

// --- Files ----------------------------------------------------------------------------

class JsonFile : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = std::filesystem::temp_directory_path() /
           ("deprit_test_json_" + std::to_string(::getpid()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(dir_);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string path(const char* name) const { return (dir_ / name).string(); }
  std::filesystem::path dir_;
};

TEST_F(JsonFile, RoundTripThroughAFile) {
  auto s = attitude::symbol_set();
  SeriesDocument doc{s, {{"H", attitude::hamiltonian(s)}}};
  write_series_file(path("h.json"), doc);
  const SeriesDocument back = read_series_file(path("h.json"));
  EXPECT_EQ(*back.find("H"), doc.series[0].second);
}

TEST_F(JsonFile, ErrorsNameThePath) {
  const std::string missing = path("missing.json");
  try {
    read_series_file(missing);
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_EQ(dynamic_cast<const ParseError*>(&e), nullptr);
    EXPECT_NE(std::string(e.what()).find(missing), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("No such file"), std::string::npos) << e.what();
  }
  try {
    read_series_file(dir_.string());
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(dir_.string()), std::string::npos) << e.what();
  }
  const std::string unwritable = path("no/such/dir/out.json");
  try {
    write_series_file(unwritable, SeriesDocument{SymbolSet::make({}, {}), {}});
    FAIL() << "no exception";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(unwritable), std::string::npos) << e.what();
  }
  const std::string bad = path("bad.json");
  std::ofstream(bad) << "{\n  \"format\": \"deprit-series-1\",\n  \"symbols\": [1]\n}\n";
  try {
    read_series_file(bad);
    FAIL() << "no exception";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.source(), bad);
    EXPECT_EQ(e.line(), 3u);
    EXPECT_EQ(e.column(), 15u);
    EXPECT_EQ(std::string(e.what()), bad + ":3:15: expected a symbol name (a string), got 1");
  }
}

// --- Malformed input ------------------------------------------------------------------

struct Malformed {
  const char* label;
  std::string text;
  std::size_t line, column;
  const char* message;  // a substring of ParseError::message()
};

// Lines 1-4 of a document whose only series' terms start on line 5, column 1.
const std::string kHead =
    "{\"format\": \"deprit-series-1\",\n"
    "\"symbols\": [\"x\", \"y\"],\n"
    "\"angles\": [\"t\"],\n"
    "\"series\": {\"f\": [\n";
std::string with_term(const std::string& t) { return kHead + t + "\n]}}\n"; }

// A one-line document with the given symbols, angles and circle pairs (raw JSON) and one
// series "f" holding `terms`.
std::string doc(const std::string& symbols, const std::string& angles, const std::string& pairs,
                const std::string& terms = "") {
  return "{\"format\": \"deprit-series-1\",\n\"symbols\": " + symbols + ",\n\"angles\": " + angles + ",\n" +
         (pairs.empty() ? "" : "\"circle_pairs\": " + pairs + ",\n") + "\"series\": {\"f\": [" + terms + "]}}";
}

std::vector<Malformed> malformed_cases() {
  const std::string deep = "{\"format\": \"deprit-series-1\", \"x\": " + std::string(200, '[');
  return {
      // Terms.
      {"fractional exponent", with_term(R"(["1", [1.5, 0], "cos", [1]])"), 5, 8, "expected an integer exponent, got 1.5"},
      {"exponent with exponent part", with_term(R"(["1", [1e0, 0], "cos", [1]])"), 5, 8, "expected an integer exponent, got 1e0"},
      {"string exponent", with_term(R"(["1", ["1", 0], "cos", [1]])"), 5, 8, "expected an integer exponent, got \"1\""},
      {"null exponent", with_term(R"(["1", [null, 0], "cos", [1]])"), 5, 8, "expected an integer exponent, got null"},
      {"too many exponents", with_term(R"(["1", [1, 0, 0], "cos", [1]])"), 5, 7, "expected 2 exponents (one per symbol), got 3"},
      {"too few exponents", with_term(R"(["1", [1], "cos", [1]])"), 5, 7, "expected 2 exponents (one per symbol), got 1"},
      {"exponents not a list", with_term(R"(["1", 1, "cos", [1]])"), 5, 7, "expected a list of exponents (one per symbol), got 1"},
      {"exponent too large", with_term(R"(["1", [200, 0], "cos", [1]])"), 5, 8, "exponent 200 outside [-127, 127]"},
      {"exponent too small", with_term(R"(["1", [0, -128], "cos", [1]])"), 5, 11, "exponent -128 outside [-127, 127]"},
      {"exponent beyond 64 bits", with_term(R"(["1", [99999999999999999999999, 0], "cos", [1]])"), 5, 8,
       "exponent 99999999999999999999999 outside"},
      {"leading zero in exponent", with_term(R"(["1", [01, 0], "cos", [1]])"), 5, 8, "leading zeros are not allowed"},
      {"lone minus", with_term(R"(["1", [-, 0], "cos", [1]])"), 5, 9, "expected a digit in a number, got ','"},
      {"bare decimal point", with_term(R"(["1", [1., 0], "cos", [1]])"), 5, 10, "expected a digit after the decimal point, got ','"},
      {"missing comma", with_term(R"(["1", [1 0], "cos", [1]])"), 5, 10, "expected ',' or ']' after an array element, got '0'"},
      {"trailing comma", with_term(R"(["1", [1, 0], "cos", [1],])"), 5, 26, "expected a value, got ']'"},
      {"numeric coefficient", with_term(R"([1, [1, 0], "cos", [1]])"), 5, 2, "expected a coefficient string \"p\" or \"p/q\", got 1"},
      {"decimal coefficient", with_term(R"(["1.5", [1, 0], "cos", [1]])"), 5, 2, "got \"1.5\""},
      {"zero denominator", with_term(R"(["3/0", [1, 0], "cos", [1]])"), 5, 2, "zero denominator in coefficient \"3/0\""},
      {"plus sign", with_term(R"(["+1", [1, 0], "cos", [1]])"), 5, 2, "got \"+1\""},
      {"leading zero in coefficient", with_term(R"(["01", [1, 0], "cos", [1]])"), 5, 2, "got \"01\""},
      {"negative denominator", with_term(R"(["1/-2", [1, 0], "cos", [1]])"), 5, 2, "got \"1/-2\""},
      {"empty denominator", with_term(R"(["1/", [1, 0], "cos", [1]])"), 5, 2, "got \"1/\""},
      {"two slashes", with_term(R"(["1/2/3", [1, 0], "cos", [1]])"), 5, 2, "got \"1/2/3\""},
      {"space in coefficient", with_term(R"([" 1", [1, 0], "cos", [1]])"), 5, 2, "got \" 1\""},
      {"empty coefficient", with_term(R"(["", [1, 0], "cos", [1]])"), 5, 2, "got \"\""},
      {"bad kind", with_term(R"(["1", [1, 0], "tan", [1]])"), 5, 15, "expected \"cos\" or \"sin\", got \"tan\""},
      {"kind in capitals", with_term(R"(["1", [1, 0], "COS", [1]])"), 5, 15, "got \"COS\""},
      {"kind not a string", with_term(R"(["1", [1, 0], 0, [1]])"), 5, 15, "expected \"cos\" or \"sin\", got 0"},
      {"too many multipliers", with_term(R"(["1", [1, 0], "cos", [1, 2]])"), 5, 22,
       "expected 1 multiplier (one per angle), got 2"},
      {"multiplier too large", with_term(R"(["1", [1, 0], "cos", [128]])"), 5, 23, "multiplier 128 outside [-127, 127]"},
      {"fractional multiplier", with_term(R"(["1", [1, 0], "cos", [0.5]])"), 5, 23, "expected an integer multiplier, got 0.5"},
      {"short term", with_term(R"(["1", [1, 0], "cos"])"), 5, 1, "a term has 4 elements"},
      {"empty term", with_term(R"([])"), 5, 1, "got 0"},
      {"long term", with_term(R"(["1", [1, 0], "cos", [1], 5])"), 5, 27, "unexpected 5th element"},
      {"term not a list", with_term(R"("1")"), 5, 1, "expected a term [COEF, [EXPONENTS], \"cos\"|\"sin\", [MULTIPLIERS]], got \"1\""},
      // Strings and literals.
      {"bad escape", with_term(R"(["\q", [1, 0], "cos", [1]])"), 5, 3, "invalid escape '\\q'"},
      {"short unicode escape", with_term(R"(["\u12G4", [1, 0], "cos", [1]])"), 5, 3, "invalid \\u escape"},
      {"lone high surrogate", with_term(R"(["\ud800", [1, 0], "cos", [1]])"), 5, 3, "unpaired surrogate"},
      {"lone low surrogate", with_term(R"(["\udc00", [1, 0], "cos", [1]])"), 5, 3, "unpaired surrogate"},
      {"raw tab in string", with_term("[\"1\t\", [1, 0], \"cos\", [1]]"), 5, 4, "control character U+0009 in a string"},
      {"raw newline in string", with_term("[\"1\n\", [1, 0], \"cos\", [1]]"), 5, 4, "control character U+000A"},
      {"invalid UTF-8", with_term("[\"\xff\", [1, 0], \"cos\", [1]]"), 5, 3, "invalid UTF-8"},
      {"overlong UTF-8", with_term("[\"\xC0\xAF\", [1, 0], \"cos\", [1]]"), 5, 3, "invalid UTF-8"},
      {"encoded surrogate", with_term("[\"\xED\xA0\x80\", [1, 0], \"cos\", [1]]"), 5, 3, "invalid UTF-8"},
      {"bad literal", with_term(R"([tru, [1, 0], "cos", [1]])"), 5, 2, "invalid literal"},
      {"stray character", with_term(R"([#])"), 5, 2, "expected a value, got '#'"},
      {"comment", with_term(R"(// no comments)"), 5, 1, "expected a value, got '/'"},
      {"single quotes", with_term(R"(['1', [1, 0], 'cos', [1]])"), 5, 2, "expected a value, got '''"},
      // Kernel rejections, located at the term.
      {"negative circle cosine", doc(R"(["c", "s"])", "[]", R"([["c", "s"]])", "\n[\"1\", [-1, 0], \"cos\", []]"), 6, 1,
       "invalid term: negative power of a circle cosine"},
      {"circle reduction leaves the range",
       doc(R"(["c", "s"])", "[]", R"([["c", "s"]])", "[\"1\", [0, 0], \"cos\", []],\n[\"1\", [2, 127], \"cos\", []]"), 6, 1,
       "invalid term: exponent or multiplier outside [-127, 127]"},
      // The top level.
      {"empty input", "", 1, 1, "expected a value, got end of input"},
      {"only whitespace", "  \n   ", 2, 4, "expected a value, got end of input"},
      {"not an object", "[]", 1, 1, "expected a deprit-series-1 object, got an array"},
      {"BOM then not an object", "\xEF\xBB\xBF 7", 1, 2, "expected a deprit-series-1 object, got 7"},
      {"wrong format", R"({"format": "deprit-series-2"})", 1, 12, "unsupported format \"deprit-series-2\"; expected \"deprit-series-1\""},
      {"format not a string", R"({"format": 1})", 1, 12, "expected \"format\": \"deprit-series-1\", got 1"},
      {"missing format", R"({"symbols": [], "angles": [], "series": {}})", 1, 1, "missing \"format\""},
      {"missing symbols", R"({"format": "deprit-series-1", "angles": [], "series": {}})", 1, 1, "missing \"symbols\""},
      {"missing angles", R"({"format": "deprit-series-1", "symbols": [], "series": {}})", 1, 1, "missing \"angles\""},
      {"missing series", "\n  {\"format\": \"deprit-series-1\", \"symbols\": [], \"angles\": []}", 2, 3, "missing \"series\""},
      {"duplicate key", R"({"format": "deprit-series-1", "format": "deprit-series-1"})", 1, 31, "duplicate key \"format\""},
      {"trailing garbage", R"({"format": "deprit-series-1", "symbols": [], "angles": [], "series": {}} x)", 1, 74,
       "unexpected 'x' after the document"},
      {"two documents", "{}\n{}", 2, 1, "unexpected '{' after the document"},
      {"truncated", R"({"format": "deprit-series-1", "symbols": [], "angles": [], "series": {)", 1, 71,
       "expected a string key in an object, got end of input"},
      {"truncated in a string", R"({"format)", 1, 9, "unterminated string, got end of input"},
      {"truncated after a backslash", R"({"format\)", 1, 10, "unterminated string, got end of input"},
      {"truncated in a number", "{\"a\": -", 1, 8, "expected a digit in a number, got end of input"},
      {"key not a string", R"({1: 2})", 1, 2, "expected a string key in an object, got '1'"},
      {"missing colon", R"({"a" 1})", 1, 6, "expected ':' after an object key, got '1'"},
      {"trailing comma in object", R"({"a": 1,})", 1, 9, "expected a string key in an object, got '}'"},
      {"missing comma in object", R"({"a": 1 "b": 2})", 1, 9, "expected ',' or '}' after an object member, got '\"'"},
      {"deep nesting", deep + std::string(200, ']') + "}", 1, 163, "nesting deeper than 128 levels"},
      {"CRLF lines", "{\r\n\"format\": 1}", 2, 11, "got 1"},
      {"columns count code points", R"({"symbols": ["θ", "x"], "format": "deprit-series-1", "angles": [], "series": {}})", 1, 14,
       "symbol name \"θ\" is not an identifier"},
      // Symbols, angles and circle pairs.
      {"symbols not a list", doc(R"("x")", "[]", ""), 2, 12, "expected a list of symbol names, got \"x\""},
      {"symbol not a string", doc(R"(["x", 1])", "[]", ""), 2, 18, "expected a symbol name (a string), got 1"},
      {"empty symbol name", doc(R"(["x", ""])", "[]", ""), 2, 18, "empty symbol name"},
      {"duplicate symbol", doc(R"(["x", "y", "x"])", "[]", ""), 2, 23, "duplicate symbol name \"x\""},
      {"angle not a string", doc("[]", "[[]]", ""), 3, 12, "expected an angle name (a string), got an array"},
      {"duplicate angle", doc("[]", R"(["t", "t"])", ""), 3, 17, "duplicate angle name \"t\""},
      {"angle named like a symbol", doc(R"(["x"])", R"(["x"])", ""), 3, 12, "angle name \"x\" is already a symbol name"},
      {"too many symbols",
       doc(R"(["a","b","c","d","e","f","g","h","i","j","k","l","m","n","o"])", "[]", ""), 2, 12,
       "at most 14 symbols are supported"},
      {"too many angles", doc("[]", R"(["a","b","c","d","e","f","g","h"])", ""), 3, 11, "at most 7 angles are supported"},
      {"circle pairs not a list", doc(R"(["c", "s"])", "[]", "{}"), 4, 17, "expected a list of circle pairs"},
      {"circle pair not a list", doc(R"(["c", "s"])", "[]", R"(["c"])"), 4, 18, "expected a circle pair [\"c\", \"s\"], got \"c\""},
      {"circle pair of three", doc(R"(["c", "s", "t"])", "[]", R"([["c", "s", "t"]])"), 4, 18,
       "a circle pair names 2 symbols [\"c\", \"s\"], got 3"},
      {"circle pair name not a string", doc(R"(["c", "s"])", "[]", R"([["c", 2]])"), 4, 24,
       "expected a symbol name (a string), got 2"},
      {"unknown name in circle pair", doc(R"(["c", "s"])", "[]", R"([["c", "z"]])"), 4, 24,
       "unknown symbol \"z\" in circle_pairs"},
      {"angle in circle pair", doc(R"(["c"])", R"(["t"])", R"([["c", "t"]])"), 4, 24, "\"t\" is an angle"},
      {"symbol in two circle pairs", doc(R"(["c", "s", "d"])", "[]", R"([["c", "s"], ["d", "c"]])"), 4, 36,
       "symbol \"c\" is already in a circle pair"},
      {"circle pair of one symbol", doc(R"(["c"])", "[]", R"([["c", "c"]])"), 4, 24, "symbol \"c\" is already in a circle pair"},
      // Series.
      {"series not an object", R"({"format": "deprit-series-1", "symbols": [], "angles": [], "series": []})", 1, 70,
       "expected an object of named series, got an array"},
      {"series not a list", R"({"format": "deprit-series-1", "symbols": [], "angles": [], "series": {"f": {}}})", 1, 76,
       "expected a list of terms for series \"f\", got an object"},
      {"duplicate series name", "{\"format\": \"deprit-series-1\", \"symbols\": [], \"angles\": [], \"series\": {\n"
                                "  \"H_0\": [],\n  \"H_0\": []}}",
       3, 3, "duplicate series name \"H_0\""},
      // Properties.
      {"properties not an object",
       R"({"format": "deprit-series-1", "symbols": [], "angles": [], "properties": [], "series": {}})", 1, 74,
       "expected an object of named strings for \"properties\", got an array"},
      {"property not a string",
       R"({"format": "deprit-series-1", "symbols": [], "angles": [], "properties": {"order": 4}, "series": {}})", 1, 84,
       "expected a string for property \"order\", got 4"},
      {"duplicate property",
       R"({"format": "deprit-series-1", "symbols": [], "angles": [], "properties": {"a": "1", "a": "2"}, "series": {}})",
       1, 85, "duplicate property \"a\""},
  };
}

TEST(JsonMalformed, EachInputIsRejectedAtTheOffendingToken) {
  for (const auto& c : malformed_cases()) {
    SCOPED_TRACE(c.label);
    try {
      read_series_json(c.text, "theory.json");
      ADD_FAILURE() << "accepted: " << c.text;
    } catch (const ParseError& e) {
      EXPECT_EQ(e.line(), c.line) << e.what();
      EXPECT_EQ(e.column(), c.column) << e.what();
      EXPECT_NE(e.message().find(c.message), std::string::npos) << e.what();
      EXPECT_EQ(std::string(e.what()),
                "theory.json:" + std::to_string(c.line) + ":" + std::to_string(c.column) + ": " + e.message());
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not a ParseError: " << e.what();
    }
  }
}

TEST(JsonMalformed, WhatReadsLikeACompilerMessage) {
  try {
    read_series_json(with_term(R"(["1", [1.5, 0], "cos", [1]])"), "theory.json");
    FAIL() << "accepted";
  } catch (const ParseError& e) {
    EXPECT_STREQ(e.what(), "theory.json:5:8: expected an integer exponent, got 1.5");
  }
}

TEST(JsonMalformed, VeryDeepNestingNeitherCrashesNorRecursesUnboundedly) {
  const std::string bomb(1000000, '[');
  EXPECT_THROW(read_series_json(bomb), ParseError);
  EXPECT_THROW(read_series_json("{\"a\": " + std::string(1000000, '{')), ParseError);
}

// --- Fuzz-ish -------------------------------------------------------------------------

TEST(JsonFuzz, TruncationsAndMutationsEitherParseOrThrowParseError) {
  auto s = SymbolSet::make({"c", "s", "x_1"}, {"u", "v"}, {{"c", "s"}});
  RandomSeries gen(7, s);
  RandomSeriesOptions o;
  o.terms = 3;
  SeriesDocument original{s, {{"f\\\"", gen(o)}, {"", Series(s)}, {"g", gen(o)}}};
  const std::string text = write_series_json(original);
  ASSERT_EQ(outcome(text), "ok");
  const std::size_t last_brace = text.rfind('}');

  std::size_t failures = 0, accepted = 0, rejected = 0;
  auto check = [&](const std::string& input, const std::string& what) {
    const std::string r = outcome(input);
    (r == "ok" ? accepted : rejected)++;
    if (r == "ok") {
      // Whatever parses must be stable under write -> read -> write.
      const std::string once = write_series_json(read_series_json(input));
      if (write_series_json(read_series_json(once)) != once && failures++ < 10) ADD_FAILURE() << what << ": unstable";
    } else if (r != "parse error" && failures++ < 10) {
      ADD_FAILURE() << what << ": " << r;
    }
  };
  const std::string replacements[] = {"",  "\"", "[",  "]",  "{",  "}",    ",",    ":",  "0",      "9", "-",
                                      "/", "\\", "x",  " ",  ".",  "e",    "\n",   "\t", "\x01",   "\xff", "\xCE",
                                      "1", "127", "128", "[0]", "\"\"", "null", "-0", "\\u0000", "]]", "[["};
  for (std::size_t i = 0; i <= text.size(); ++i) {
    const std::string prefix = text.substr(0, i);
    if (i <= last_brace) {
      if (outcome(prefix) != "parse error" && failures++ < 10) ADD_FAILURE() << "prefix of " << i << " bytes: " << outcome(prefix);
    } else {
      check(prefix, "prefix");
    }
    if (i == text.size()) break;
    for (const auto& r : replacements) {
      check(text.substr(0, i) + r + text.substr(i + 1), "replace byte " + std::to_string(i) + " by '" + r + "'");
      check(text.substr(0, i) + r + text.substr(i), "insert '" + r + "' at " + std::to_string(i));
    }
  }
  EXPECT_EQ(failures, 0u);
  // Both outcomes must be common, or the loop would not be exercising much.
  EXPECT_GT(accepted, 1000u);
  EXPECT_GT(rejected, 10000u);
  std::printf("fuzz: %zu mutations accepted, %zu rejected\n", accepted, rejected);
}

}  // namespace
}  // namespace deprit

namespace {
// The number tables of deprit propagate --input.
TEST(NumberTable, ReadsGroupsOfNumbersInOrder) {
  const deprit::NumberTable t = deprit::read_number_table(R"({"state": {"ell": 0.5, "M": 1e0}, "params": {"n": -2.5E-4}})");
  ASSERT_EQ(t.size(), 2u);
  EXPECT_EQ(t[0].first, "state");
  ASSERT_EQ(t[0].second.size(), 2u);
  EXPECT_EQ(t[0].second[0].first, "ell");
  EXPECT_EQ(t[0].second[0].second, 0.5);
  EXPECT_EQ(t[0].second[1].second, 1.0);
  EXPECT_EQ(t[1].second[0].second, -2.5e-4);
}

void expect_error(const std::string& text, std::size_t line, std::size_t column, const std::string& words) {
  try {
    deprit::read_number_table(text, "in.json");
    ADD_FAILURE() << "no error for " << text;
  } catch (const deprit::ParseError& e) {
    EXPECT_EQ(e.line(), line) << e.what();
    EXPECT_EQ(e.column(), column) << e.what();
    EXPECT_NE(e.message().find(words), std::string::npos) << e.what();
  }
}

TEST(NumberTable, ErrorsSayWhereAndWhat) {
  expect_error("{\"state\": {\"ell\": \"x\"}}", 1, 19, "expected a number");
  expect_error("{\"state\": [1]}", 1, 11, "expected an object of numbers");
  expect_error("{\"a\": {}, \"a\": {}}", 1, 11, "duplicate key");
  expect_error("{\"a\": {\"x\": 1,\n \"x\": 2}}", 2, 2, "duplicate key");
  expect_error("{\"a\": {\"x\": 1e999}}", 1, 13, "not a finite");
  expect_error("{\"a\": {\"x\": 1}", 1, 15, "");
  expect_error("[]", 1, 1, "expected an object");
}
}  // namespace
