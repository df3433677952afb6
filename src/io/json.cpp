#include "deprit/io/json.hpp"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <charconv>
#include <cstdint>
#include <cstdio>
#include <map>
#include <optional>
#include <set>
#include <span>
#include <system_error>

#include "deprit/io/input_file.hpp"
#include "deprit/io/output_file.hpp"
#include "deprit/kernel/key.hpp"

namespace deprit {

namespace {

constexpr std::string_view kFormat = "deprit-series-1";
constexpr std::string_view kBom = "\xEF\xBB\xBF";
constexpr std::string_view kTermShape = "[COEF, [EXPONENTS], \"cos\"|\"sin\", [MULTIPLIERS]]";
// Far beyond the 4 levels the format needs, and small enough that the recursive
// skipping of unknown keys cannot overflow the stack.
constexpr int kMaxDepth = 128;

// --- UTF-8 and JSON string literals ---------------------------------------------------

// Length of the well-formed UTF-8 sequence starting at s[i], or 0. Overlong forms,
// surrogates and code points above U+10FFFF are rejected, as RFC 3629 requires.
std::size_t utf8_sequence_length(std::string_view s, std::size_t i) {
  const auto b0 = static_cast<unsigned char>(s[i]);
  if (b0 < 0x80) return 1;
  std::size_t n = 0;
  unsigned lo = 0x80, hi = 0xBF;
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    if (b0 == 0xE0) lo = 0xA0;
    if (b0 == 0xED) hi = 0x9F;
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    if (b0 == 0xF0) lo = 0x90;
    if (b0 == 0xF4) hi = 0x8F;
  } else {
    return 0;
  }
  if (s.size() - i < n) return 0;
  for (std::size_t k = 1; k < n; ++k) {
    const auto b = static_cast<unsigned char>(s[i + k]);
    if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xBF)) return 0;
  }
  return n;
}

bool is_valid_utf8(std::string_view s) {
  for (std::size_t i = 0; i < s.size();) {
    const std::size_t n = utf8_sequence_length(s, i);
    if (n == 0) return false;
    i += n;
  }
  return true;
}

constexpr std::string_view kIdentifierGrammar = "(a letter, then letters, digits or '_', at most 32 characters)";

bool is_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }

}  // namespace

bool is_identifier(std::string_view name) {
  if (name.empty() || name.size() > kMaxNameLength || !is_letter(name[0])) return false;
  return std::all_of(name.begin(), name.end(), [](char c) { return is_letter(c) || (c >= '0' && c <= '9') || c == '_'; });
}

namespace {

void append_utf8(std::string& out, std::uint32_t cp) {
  if (cp < 0x80) {
    out.push_back(static_cast<char>(cp));
  } else if (cp < 0x800) {
    out.push_back(static_cast<char>(0xC0 | (cp >> 6)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else if (cp < 0x10000) {
    out.push_back(static_cast<char>(0xE0 | (cp >> 12)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  } else {
    out.push_back(static_cast<char>(0xF0 | (cp >> 18)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 12) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | ((cp >> 6) & 0x3F)));
    out.push_back(static_cast<char>(0x80 | (cp & 0x3F)));
  }
}

void append_quoted(std::string& out, std::string_view s) {
  static constexpr char kHex[] = "0123456789abcdef";
  out.push_back('"');
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (c) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\b': out += "\\b"; break;
      case '\f': out += "\\f"; break;
      case '\n': out += "\\n"; break;
      case '\r': out += "\\r"; break;
      case '\t': out += "\\t"; break;
      default:
        if (c < 0x20) {
          out += "\\u00";
          out.push_back(kHex[c >> 4]);
          out.push_back(kHex[c & 0xF]);
        } else {
          out.push_back(ch);
        }
    }
  }
  out.push_back('"');
}

std::string quoted(std::string_view s) {
  std::string out;
  append_quoted(out, s);
  return out;
}

// For error messages: a hostile document may hold a megabyte-long string.
std::string quoted_short(std::string_view s) {
  constexpr std::size_t kLimit = 40;
  if (s.size() <= kLimit) return quoted(s);
  std::size_t cut = kLimit;
  while (cut > 0 && (static_cast<unsigned char>(s[cut]) & 0xC0) == 0x80) --cut;  // whole code points only
  return quoted(s.substr(0, cut)) + "...";
}

// For error messages: a number as written, its middle elided past 40 characters, so that a
// 5000-digit exponent does not become a 5000-character message.
std::string number_short(std::string_view raw) {
  constexpr std::size_t kLimit = 40;
  if (raw.size() <= kLimit) return std::string(raw);
  return std::string(raw.substr(0, 16)) + "..." + std::string(raw.substr(raw.size() - 4)) + " (" +
         std::to_string(raw.size()) + " characters)";
}

std::string plural(std::size_t n, std::string_view word) {
  return std::to_string(n) + " " + std::string(word) + (n == 1 ? "" : "s");
}

bool is_digit(int c) { return c >= '0' && c <= '9'; }

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

// --- Positions and the lexical layer ---------------------------------------------------

// Positions are kept as byte offsets and turned into line:column only when an error is
// raised, which keeps the hot path free of bookkeeping.
struct Position {
  std::size_t line = 1, column = 1;
};

Position locate(std::string_view text, std::size_t offset) {
  Position p;
  const std::size_t start = text.starts_with(kBom) ? kBom.size() : 0;
  offset = std::min(offset, text.size());
  for (std::size_t i = start; i < offset; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++p.line;
      p.column = 1;
    } else if ((c & 0xC0) != 0x80) {
      ++p.column;
    }
  }
  return p;
}

constexpr int kEnd = -1;

class Lexer {
 public:
  Lexer(std::string_view text, std::string_view source) : text_(text), source_(source) {
    if (text_.starts_with(kBom)) pos_ = kBom.size();
  }

  [[noreturn]] void fail(std::size_t offset, const std::string& message) const {
    const Position p = locate(text_, offset);
    throw ParseError(std::string(source_), p.line, p.column, message);
  }

  std::size_t pos() const noexcept { return pos_; }
  void seek(std::size_t offset) noexcept { pos_ = offset; }

  // The next significant character (whitespace skipped), or kEnd.
  int peek() {
    while (pos_ < text_.size()) {
      const char c = text_[pos_];
      if (c != ' ' && c != '\t' && c != '\n' && c != '\r') return static_cast<unsigned char>(c);
      ++pos_;
    }
    return kEnd;
  }

  std::string describe_char(std::size_t offset) const {
    if (offset >= text_.size()) return "end of input";
    const auto c = static_cast<unsigned char>(text_[offset]);
    if (c >= 0x20 && c < 0x7F) return std::string("'") + static_cast<char>(c) + "'";
    char buf[32];
    if (c < 0x80) {
      std::snprintf(buf, sizeof buf, "control character U+%04X", c);
      return buf;
    }
    if (const std::size_t n = utf8_sequence_length(text_, offset)) return "'" + std::string(text_.substr(offset, n)) + "'";
    std::snprintf(buf, sizeof buf, "byte 0x%02X (not UTF-8)", c);
    return buf;
  }

  // Consumes one complete JSON value, checking its syntax.
  void skip_value(int depth) {
    const int c = peek();
    const std::size_t at = pos_;
    if (c == '{' || c == '[') {
      if (depth >= kMaxDepth) fail(at, "nesting deeper than " + std::to_string(kMaxDepth) + " levels");
      ++pos_;
      bool first = true;
      if (c == '{') {
        std::size_t key_at = 0;
        while (next_member(first, key_at)) skip_value(depth + 1);
      } else {
        while (next_element(first)) skip_value(depth + 1);
      }
    } else if (c == '"') {
      read_string();
    } else if (c == '-' || is_digit(c)) {
      read_number();
    } else if (c == 't' || c == 'f' || c == 'n') {
      read_literal();
    } else {
      fail(at, "expected a value, got " + describe_char(at));
    }
  }

  // Array iteration, after the '[' has been consumed: true when positioned at the next
  // element, false once the ']' has been consumed.
  bool next_element(bool& first) {
    int c = peek();
    if (first) {
      first = false;
      if (c == ']') {
        ++pos_;
        return false;
      }
      return true;
    }
    if (c == ']') {
      ++pos_;
      return false;
    }
    if (c != ',') fail(pos_, "expected ',' or ']' after an array element, got " + describe_char(pos_));
    ++pos_;
    peek();
    return true;
  }

  // Object iteration, after the '{' has been consumed: true when positioned at the next
  // member's value (its decoded key in key()), false once the '}' has been consumed.
  bool next_member(bool& first, std::size_t& key_at) {
    int c = peek();
    if (first) {
      first = false;
      if (c == '}') {
        ++pos_;
        return false;
      }
    } else {
      if (c == '}') {
        ++pos_;
        return false;
      }
      if (c != ',') fail(pos_, "expected ',' or '}' after an object member, got " + describe_char(pos_));
      ++pos_;
      c = peek();
    }
    if (c != '"') fail(pos_, "expected a string key in an object, got " + describe_char(pos_));
    key_at = pos_;
    key_ = read_string();
    if (peek() != ':') fail(pos_, "expected ':' after an object key, got " + describe_char(pos_));
    ++pos_;
    peek();
    return true;
  }
  const std::string& key() const noexcept { return key_; }

  // At a '"': the decoded string.
  std::string read_string() {
    ++pos_;
    std::string out;
    while (true) {
      const std::size_t run = pos_;
      while (pos_ < text_.size()) {
        const auto c = static_cast<unsigned char>(text_[pos_]);
        if (c == '"' || c == '\\' || c < 0x20 || c >= 0x80) break;
        ++pos_;
      }
      out.append(text_.substr(run, pos_ - run));
      if (pos_ >= text_.size()) fail(pos_, "unterminated string, got end of input");
      const auto c = static_cast<unsigned char>(text_[pos_]);
      if (c == '"') {
        ++pos_;
        return out;
      }
      if (c == '\\') {
        read_escape(out);
      } else if (c < 0x20) {
        fail(pos_, describe_char(pos_) + " in a string (control characters must be escaped)");
      } else {
        const std::size_t n = utf8_sequence_length(text_, pos_);
        if (n == 0) fail(pos_, "invalid UTF-8 in a string: " + describe_char(pos_));
        out.append(text_.substr(pos_, n));
        pos_ += n;
      }
    }
  }

  // At '-' or a digit: the raw text of a number that follows RFC 8259's grammar.
  std::string_view read_number() {
    const std::size_t start = pos_;
    auto digit_here = [&] { return pos_ < text_.size() && is_digit(text_[pos_]); };
    auto digits = [&](const char* where) {
      if (!digit_here()) fail(pos_, std::string("expected a digit ") + where + ", got " + describe_char(pos_));
      while (digit_here()) ++pos_;
    };
    if (text_[pos_] == '-') ++pos_;
    if (pos_ < text_.size() && text_[pos_] == '0') {
      ++pos_;
      if (digit_here()) fail(start, "leading zeros are not allowed in a number");
    } else {
      digits("in a number");
    }
    if (pos_ < text_.size() && text_[pos_] == '.') {
      ++pos_;
      digits("after the decimal point");
    }
    if (pos_ < text_.size() && (text_[pos_] == 'e' || text_[pos_] == 'E')) {
      ++pos_;
      if (pos_ < text_.size() && (text_[pos_] == '+' || text_[pos_] == '-')) ++pos_;
      digits("in the exponent of a number");
    }
    return text_.substr(start, pos_ - start);
  }

  // A short description of the value at `offset`, for "expected X, got Y" messages.
  std::string describe_value(std::size_t offset) {
    const std::size_t saved = pos_;
    pos_ = offset;
    std::string d;
    const int c = peek();
    if (c == '"')
      d = quoted_short(read_string());
    else if (c == '-' || is_digit(c))
      d = std::string(read_number());
    else if (c == '[')
      d = "an array";
    else if (c == '{')
      d = "an object";
    else if (text_.substr(pos_).starts_with("true"))
      d = "true";
    else if (text_.substr(pos_).starts_with("false"))
      d = "false";
    else if (text_.substr(pos_).starts_with("null"))
      d = "null";
    else
      d = describe_char(pos_);
    pos_ = saved;
    return d;
  }

 private:
  void read_literal() {
    for (std::string_view word : {"true", "false", "null"})
      if (text_.substr(pos_).starts_with(word)) {
        pos_ += word.size();
        return;
      }
    fail(pos_, "invalid literal (expected a value such as true, false or null), got " + describe_char(pos_));
  }

  // At a '\\' inside a string.
  void read_escape(std::string& out) {
    const std::size_t at = pos_;
    if (pos_ + 1 >= text_.size()) fail(pos_ + 1, "unterminated string, got end of input");
    const char e = text_[pos_ + 1];
    pos_ += 2;
    switch (e) {
      case '"': out.push_back('"'); return;
      case '\\': out.push_back('\\'); return;
      case '/': out.push_back('/'); return;
      case 'b': out.push_back('\b'); return;
      case 'f': out.push_back('\f'); return;
      case 'n': out.push_back('\n'); return;
      case 'r': out.push_back('\r'); return;
      case 't': out.push_back('\t'); return;
      case 'u': break;
      default:
        if (e > 0x20 && e < 0x7F) fail(at, std::string("invalid escape '\\") + e + "' in a string");
        fail(at, "invalid escape in a string: backslash followed by " + describe_char(at + 1));
    }
    std::uint32_t cp = read_hex4(at);
    if (cp >= 0xDC00 && cp <= 0xDFFF) fail(at, "unpaired surrogate in a \\u escape");
    if (cp >= 0xD800 && cp <= 0xDBFF) {
      if (!text_.substr(pos_).starts_with("\\u")) fail(at, "unpaired surrogate in a \\u escape");
      const std::size_t low_at = pos_;
      pos_ += 2;
      const std::uint32_t low = read_hex4(low_at);
      if (low < 0xDC00 || low > 0xDFFF) fail(at, "unpaired surrogate in a \\u escape");
      cp = 0x10000 + ((cp - 0xD800) << 10) + (low - 0xDC00);
    }
    append_utf8(out, cp);
  }

  // After "\u": four hex digits.
  std::uint32_t read_hex4(std::size_t escape_at) {
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) {
      const int h = pos_ < text_.size() ? hex_value(text_[pos_]) : -1;
      if (h < 0) fail(escape_at, "invalid \\u escape: expected 4 hex digits");
      v = v * 16 + static_cast<std::uint32_t>(h);
      ++pos_;
    }
    return v;
  }

  std::string_view text_;
  std::string_view source_;
  std::size_t pos_ = 0;
  std::string key_;
};

// --- The deprit-series-1 layer ---------------------------------------------------------

struct NameAt {
  std::string name;
  std::size_t at;
};

class DocumentReader {
 public:
  explicit DocumentReader(Lexer& lex) : lex_(lex) {}

  SeriesDocument read(std::size_t root) {
    lex_.seek(root);
    if (lex_.peek() != '{') fail(root, "expected a " + std::string(kFormat) + " object, got " + lex_.describe_value(root));
    lex_.seek(root + 1);

    std::map<std::string, std::size_t> members;  // key -> value offset
    bool first = true;
    std::size_t key_at = 0;
    while (lex_.next_member(first, key_at)) {
      if (!members.emplace(lex_.key(), lex_.pos()).second) fail(key_at, "duplicate key " + quoted_short(lex_.key()));
      lex_.skip_value(1);
    }
    auto require = [&](const char* key) {
      auto it = members.find(key);
      if (it == members.end()) fail(root, std::string("missing \"") + key + "\"");
      return it->second;
    };
    auto optional = [&](const char* key) -> std::optional<std::size_t> {
      auto it = members.find(key);
      if (it == members.end()) return std::nullopt;
      return it->second;
    };

    // Checked in document-schema order, so that the first problem reported is the most
    // fundamental one.
    read_format(require("format"));
    const std::size_t symbols_at = require("symbols");
    const std::vector<NameAt> symbols = read_names(symbols_at, "symbol");
    const std::size_t angles_at = require("angles");
    const std::vector<NameAt> angles = read_names(angles_at, "angle");
    SeriesDocument doc;
    doc.symbols = make_symbol_set(symbols, symbols_at, angles, angles_at, optional("circle_pairs"));
    if (const auto at = optional("properties")) read_properties(*at, doc);
    read_series_map(require("series"), doc);
    return doc;
  }

 private:
  [[noreturn]] void fail(std::size_t at, const std::string& message) const { lex_.fail(at, message); }

  int peek_at(std::size_t at) {
    lex_.seek(at);
    return lex_.peek();
  }

  // Positions the lexer just inside the array at `at`.
  void open_array(std::size_t at, const std::string& expected) {
    if (peek_at(at) != '[') fail(at, "expected " + expected + ", got " + lex_.describe_value(at));
    lex_.seek(at + 1);
  }

  std::string read_string_at(std::size_t at, const std::string& expected) {
    if (peek_at(at) != '"') fail(at, "expected " + expected + ", got " + lex_.describe_value(at));
    return lex_.read_string();
  }

  void read_format(std::size_t at) {
    const std::string expected = "\"format\": " + quoted(kFormat);
    const std::string f = read_string_at(at, expected);
    if (f != kFormat) fail(at, "unsupported format " + quoted_short(f) + "; expected " + quoted(kFormat));
  }

  std::vector<NameAt> read_names(std::size_t at, const char* what) {
    open_array(at, std::string("a list of ") + what + " names");
    std::vector<NameAt> names;
    bool first = true;
    while (lex_.next_element(first)) {
      const std::size_t name_at = lex_.pos();
      const char* article = std::string_view(what).starts_with('a') ? "an " : "a ";
      std::string name = read_string_at(name_at, article + std::string(what) + " name (a string)");
      if (name.empty()) fail(name_at, std::string("empty ") + what + " name");
      if (!is_identifier(name))
        fail(name_at, std::string(what) + " name " + quoted_short(name) + " is not an identifier " +
                          std::string(kIdentifierGrammar));
      names.push_back({std::move(name), name_at});
    }
    return names;
  }

  SymbolSetPtr make_symbol_set(const std::vector<NameAt>& symbols, std::size_t symbols_at,
                               const std::vector<NameAt>& angles, std::size_t angles_at,
                               std::optional<std::size_t> circles_at) {
    std::map<std::string_view, bool> seen;  // name -> is a symbol
    for (const auto& s : symbols)
      if (!seen.emplace(s.name, true).second) fail(s.at, "duplicate symbol name " + quoted_short(s.name));
    for (const auto& a : angles) {
      auto [it, fresh] = seen.emplace(a.name, false);
      if (!fresh) fail(a.at, it->second ? "angle name " + quoted_short(a.name) + " is already a symbol name"
                                        : "duplicate angle name " + quoted_short(a.name));
    }

    std::vector<std::pair<std::string, std::string>> pairs;
    if (circles_at) {
      open_array(*circles_at, "a list of circle pairs [\"c\", \"s\"]");
      std::set<std::string> used;
      bool first = true;
      while (lex_.next_element(first)) {
        const std::size_t pair_at = lex_.pos();
        open_array(pair_at, "a circle pair [\"c\", \"s\"]");
        std::vector<NameAt> names;
        bool inner = true;
        while (lex_.next_element(inner)) {
          const std::size_t name_at = lex_.pos();
          names.push_back({read_string_at(name_at, "a symbol name (a string)"), name_at});
        }
        if (names.size() != 2)
          fail(pair_at, "a circle pair names 2 symbols [\"c\", \"s\"], got " + std::to_string(names.size()));
        for (const auto& n : names) {
          auto it = seen.find(n.name);
          if (it == seen.end()) fail(n.at, "unknown symbol " + quoted_short(n.name) + " in circle_pairs");
          if (!it->second) fail(n.at, quoted_short(n.name) + " is an angle; circle pairs bind symbols");
          if (!used.insert(n.name).second) fail(n.at, "symbol " + quoted_short(n.name) + " is already in a circle pair");
        }
        pairs.emplace_back(names[0].name, names[1].name);
      }
    }

    std::vector<std::string> symbol_names, angle_names;
    for (const auto& s : symbols) symbol_names.push_back(s.name);
    for (const auto& a : angles) angle_names.push_back(a.name);
    try {
      return SymbolSet::make(std::move(symbol_names), std::move(angle_names), pairs);
    } catch (const std::logic_error& e) {
      // The kernel owns the limits on the counts; we only choose where to point.
      fail(angles.size() > kMaxAngles ? angles_at : symbols_at, e.what());
    }
  }

  // Calls read(name, value offset) for each member of the object at `at`, in order; the
  // read must leave the lexer just past the value. ParseError if `at` is not an object
  // (`expected` describes it) or a name repeats (`duplicate` names what repeated).
  template <class Read>
  void for_each_member(std::size_t at, const std::string& expected, const char* duplicate, Read&& read) {
    if (peek_at(at) != '{') fail(at, "expected " + expected + ", got " + lex_.describe_value(at));
    lex_.seek(at + 1);
    std::set<std::string> names;
    bool first = true;
    std::size_t key_at = 0;
    while (lex_.next_member(first, key_at)) {
      std::string name = lex_.key();
      if (!names.insert(name).second) fail(key_at, std::string(duplicate) + " " + quoted_short(name));
      read(std::move(name), lex_.pos());
    }
  }

  void read_properties(std::size_t at, SeriesDocument& doc) {
    for_each_member(at, "an object of named strings for \"properties\"", "duplicate property",
                    [&](std::string name, std::size_t value_at) {
                      std::string value = read_string_at(value_at, "a string for property " + quoted_short(name));
                      doc.properties.emplace_back(std::move(name), std::move(value));
                    });
  }

  void read_series_map(std::size_t at, SeriesDocument& doc) {
    for_each_member(at, "an object of named series", "duplicate series name", [&](std::string name, std::size_t value_at) {
      Series s = read_series(value_at, name, doc.symbols);
      doc.series.emplace_back(std::move(name), std::move(s));
    });
  }

  Series read_series(std::size_t at, const std::string& name, const SymbolSetPtr& symbols) {
    open_array(at, "a list of terms for series " + quoted_short(name));
    std::vector<TermSpec> terms;
    std::vector<std::size_t> term_at;
    bool first = true;
    while (lex_.next_element(first)) {
      term_at.push_back(lex_.pos());
      terms.push_back(read_term(lex_.pos(), *symbols));
      limit_expansion(terms.back(), *symbols, term_at.back());
    }
    const std::size_t end = lex_.pos();
    Series s = build(symbols, terms, term_at, at);
    lex_.seek(end);
    return s;
  }

  Series build(const SymbolSetPtr& symbols, const std::vector<TermSpec>& terms, const std::vector<std::size_t>& term_at,
               std::size_t series_at) {
    try {
      return Series(symbols, terms);
    } catch (const std::exception& whole) {
      if (!is_kernel_rejection(whole)) throw;
      // Rare, so it is cheap enough to find the culprit by building the terms one by one.
      for (std::size_t i = 0; i < terms.size(); ++i) {
        try {
          Series(symbols, std::span<const TermSpec>(&terms[i], 1));
        } catch (const std::exception& e) {
          if (!is_kernel_rejection(e)) throw;
          fail(term_at[i], std::string("invalid term: ") + e.what());
        }
      }
      fail(series_at, std::string("invalid series: ") + whole.what());
    }
  }

  // The normal form rewrites sin^e (e >= 2) of a circle pair as a polynomial in cos: e/2 + 1
  // terms, multiplied over the pairs, so that a few bytes (s1^60 s2^60) can stand for a
  // thousand terms. A document may expand to at most kExpansion terms per term it writes
  // (plus kExpansionSlack for small hand-written ones), counted before any is built: memory
  // stays in proportion to the file (a canonical document, as the writer writes it, does
  // not expand at all).
  static constexpr std::size_t kExpansion = 16, kExpansionSlack = 1 << 16;
  void limit_expansion(const TermSpec& t, const SymbolSet& symbols, std::size_t at) {
    std::size_t factor = 1;
    for (const CirclePair& p : symbols.circle_pairs()) {
      const int e = t.exponents[p.sin_index];
      if (e >= 2) factor = std::min<std::size_t>(factor * static_cast<std::size_t>(e / 2 + 1), std::size_t(1) << 40);
    }
    ++input_terms_;
    expanded_terms_ += factor;
    if (expanded_terms_ > kExpansion * input_terms_ + kExpansionSlack)
      fail(at, "the powers of sines in this document expand to more than " + std::to_string(kExpansion) +
                   " terms per term written (" + std::to_string(expanded_terms_) + " terms from " +
                   std::to_string(input_terms_) + "); write them reduced, as the writer does");
  }

  // Input the kernel refuses (domain, range, overflow errors) — not resource exhaustion,
  // which must propagate as itself.
  static bool is_kernel_rejection(const std::exception& e) {
    return dynamic_cast<const std::logic_error*>(&e) != nullptr || dynamic_cast<const std::runtime_error*>(&e) != nullptr;
  }

  TermSpec read_term(std::size_t at, const SymbolSet& symbols) {
    open_array(at, "a term " + std::string(kTermShape));
    TermSpec t;
    std::size_t count = 0;
    bool first = true;
    while (lex_.next_element(first)) {
      const std::size_t item_at = lex_.pos();
      switch (count) {
        case 0: t.coef = read_coefficient(item_at); break;
        case 1: t.exponents = read_integers(item_at, symbols.symbol_count(), "exponent", "symbol"); break;
        case 2: t.is_sin = read_kind(item_at); break;
        case 3: t.multipliers = read_integers(item_at, symbols.angle_count(), "multiplier", "angle"); break;
        default: fail(item_at, "unexpected 5th element; a term is " + std::string(kTermShape));
      }
      ++count;
    }
    if (count < 4) fail(at, "a term has 4 elements " + std::string(kTermShape) + ", got " + std::to_string(count));
    return t;
  }

  Rational read_coefficient(std::size_t at) {
    const std::string expected = "a coefficient string \"p\" or \"p/q\"";
    const std::string s = read_string_at(at, expected);
    // -?(0|[1-9][0-9]*)(/[1-9][0-9]*)? : the writer's form, minus the lowest-terms rule.
    std::size_t i = 0;
    auto integer = [&] {
      const std::size_t start = i;
      while (i < s.size() && is_digit(s[i])) ++i;
      return std::string_view(s).substr(start, i - start);
    };
    if (i < s.size() && s[i] == '-') ++i;
    const std::string_view num = integer();
    bool ok = !num.empty() && (num.size() == 1 || num[0] != '0');
    if (ok && i < s.size()) {
      ok = s[i] == '/';
      ++i;
      const std::string_view den = integer();
      if (ok && den == "0" && i == s.size()) fail(at, "zero denominator in coefficient " + quoted_short(s));
      ok = ok && !den.empty() && den[0] != '0';
    }
    if (!ok || i != s.size()) fail(at, "expected " + expected + ", got " + quoted_short(s));
    try {
      return Rational::parse(s);
    } catch (const std::logic_error& e) {
      fail(at, e.what());
    }
  }

  bool read_kind(std::size_t at) {
    const std::string expected = "\"cos\" or \"sin\"";
    if (peek_at(at) == '"') {
      const std::string k = lex_.read_string();
      if (k == "cos") return false;
      if (k == "sin") return true;
    }
    fail(at, "expected " + expected + ", got " + lex_.describe_value(at));
  }

  std::vector<int> read_integers(std::size_t at, std::size_t count, const char* what, const char* per) {
    open_array(at, std::string("a list of ") + what + "s (one per " + per + ")");
    std::vector<int> values;
    values.reserve(count);
    bool first = true;
    while (lex_.next_element(first)) values.push_back(read_digit(lex_.pos(), what));
    if (values.size() != count)
      fail(at, "expected " + plural(count, what) + " (one per " + per + "), got " + std::to_string(values.size()));
    return values;
  }

  int read_digit(std::size_t at, const char* what) {
    const int c = peek_at(at);
    if (c == '-' || is_digit(c)) {
      const std::string_view raw = lex_.read_number();
      if (raw.find_first_of(".eE") == std::string_view::npos) {
        long long v = 0;
        const auto [end, ec] = std::from_chars(raw.data(), raw.data() + raw.size(), v);
        if (ec == std::errc() && end == raw.data() + raw.size() && v >= -kDigitMax && v <= kDigitMax)
          return static_cast<int>(v);
        fail(at, std::string(what) + " " + number_short(raw) + " outside [-" + std::to_string(kDigitMax) + ", " +
                     std::to_string(kDigitMax) + "]");
      }
    }
    fail(at, std::string("expected an integer ") + what + ", got " + lex_.describe_value(at));
  }

  Lexer& lex_;
  std::size_t input_terms_ = 0, expanded_terms_ = 0;
};

// --- Writing ---------------------------------------------------------------------------

void append_int(std::string& out, int v) {
  char buf[16];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);
  out.append(buf, r.ptr);
}

void append_ints(std::string& out, const std::vector<int>& v) {
  out.push_back('[');
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i) out += ", ";
    append_int(out, v[i]);
  }
  out.push_back(']');
}

void append_names(std::string& out, const std::vector<std::string>& names) {
  out.push_back('[');
  for (std::size_t i = 0; i < names.size(); ++i) {
    if (i) out += ", ";
    append_quoted(out, names[i]);
  }
  out.push_back(']');
}

void require_identifier(std::string_view name, const char* what) {
  if (!is_identifier(name))
    throw std::invalid_argument(std::string("write_series_json: ") + what + " name " + quoted_short(name) +
                                " is not an identifier " + std::string(kIdentifierGrammar));
}

void require_utf8(std::string_view name, const char* what) {
  if (!is_valid_utf8(name)) throw std::invalid_argument(std::string("write_series_json: ") + what + " name is not valid UTF-8");
}

}  // namespace

std::string json_quoted(std::string_view s) { return quoted(s); }

ParseError::ParseError(std::string source, std::size_t line, std::size_t column, const std::string& what)
    : std::runtime_error(source + ":" + std::to_string(line) + ":" + std::to_string(column) + ": " + what),
      source_(std::move(source)),
      line_(line),
      column_(column),
      message_(what) {}

const Series* SeriesDocument::find(std::string_view name) const {
  for (const auto& [n, s] : series)
    if (n == name) return &s;
  return nullptr;
}

std::string write_series_json(const SeriesDocument& doc) {
  if (!doc.symbols) throw std::invalid_argument("write_series_json: the document has no symbol set");
  const SymbolSet& syms = *doc.symbols;
  for (const auto& s : syms.symbols()) require_identifier(s, "symbol");
  for (const auto& a : syms.angles()) require_identifier(a, "angle");
  std::set<std::string_view> properties;
  for (const auto& [name, value] : doc.properties) {
    require_utf8(name, "a property");
    if (!is_valid_utf8(value))
      throw std::invalid_argument("write_series_json: the value of property " + quoted_short(name) + " is not valid UTF-8");
    if (!properties.insert(name).second)
      throw std::invalid_argument("write_series_json: duplicate property " + quoted_short(name));
  }
  std::set<std::string_view> names;
  std::size_t total_terms = 0;
  for (const auto& [name, s] : doc.series) {
    require_utf8(name, "a series");
    if (!names.insert(name).second) throw std::invalid_argument("write_series_json: duplicate series name " + quoted_short(name));
    if (!(s.symbols() == doc.symbols || (s.symbols() && *s.symbols() == syms)))
      throw std::invalid_argument("write_series_json: series " + quoted_short(name) +
                                  " is not built on the document's symbol set");
    total_terms += s.size();
  }

  std::string out;
  out.reserve(256 + total_terms * (16 + 3 * (syms.symbol_count() + syms.angle_count())));
  out += "{\n  \"format\": ";
  append_quoted(out, kFormat);
  out += ",\n  \"symbols\": ";
  append_names(out, syms.symbols());
  out += ",\n  \"angles\": ";
  append_names(out, syms.angles());
  out += ",\n  \"circle_pairs\": [";
  for (std::size_t i = 0; i < syms.circle_pairs().size(); ++i) {
    const CirclePair& p = syms.circle_pairs()[i];
    if (i) out += ", ";
    append_names(out, {syms.symbols()[p.cos_index], syms.symbols()[p.sin_index]});
  }
  out += "]";
  if (!doc.properties.empty()) {
    out += ",\n  \"properties\": {";
    for (std::size_t i = 0; i < doc.properties.size(); ++i) {
      if (i) out += ", ";
      append_quoted(out, doc.properties[i].first);
      out += ": ";
      append_quoted(out, doc.properties[i].second);
    }
    out += "}";
  }
  out += ",\n  \"series\": {";
  for (std::size_t k = 0; k < doc.series.size(); ++k) {
    const auto& [name, s] = doc.series[k];
    out += k ? ",\n    " : "\n    ";
    append_quoted(out, name);
    out += ": [";
    for (std::size_t i = 0; i < s.terms().size(); ++i) {
      const TermSpec t = s.unpack(s.terms()[i]);
      out += i ? ",\n      [" : "\n      [";
      append_quoted(out, t.coef.to_string());
      out += ", ";
      append_ints(out, t.exponents);
      out += t.is_sin ? ", \"sin\", " : ", \"cos\", ";
      append_ints(out, t.multipliers);
      out.push_back(']');
    }
    out += s.is_zero() ? "]" : "\n    ]";
  }
  out += doc.series.empty() ? "}\n}\n" : "\n  }\n}\n";
  return out;
}

namespace {
// Syntax first, over the whole text, so that a damaged document is reported as such
// rather than through whatever semantic check happens to run into the damage. Returns the
// offset of the root value.
std::size_t check_syntax(Lexer& lex) {
  lex.peek();
  const std::size_t root = lex.pos();
  lex.skip_value(0);
  if (lex.peek() != kEnd) lex.fail(lex.pos(), "unexpected " + lex.describe_char(lex.pos()) + " after the document");
  return root;
}
}  // namespace

SeriesDocument read_series_json(std::string_view text, std::string_view source) {
  Lexer lex(text, source);
  const std::size_t root = check_syntax(lex);
  return DocumentReader(lex).read(root);
}

void write_series_file(const std::string& path, const SeriesDocument& doc) {
  write_file_atomically(path, write_series_json(doc));
}

NumberTable read_number_table(std::string_view text, std::string_view source) {
  Lexer lex(text, source);
  const std::size_t root = check_syntax(lex);
  lex.seek(root);
  if (lex.peek() != '{') lex.fail(root, "expected an object, got " + lex.describe_value(root));
  lex.seek(root + 1);
  NumberTable table;
  std::set<std::string> groups;  // the duplicate checks must stay O(n log n) on hostile input
  bool first = true;
  std::size_t key_at = 0;
  while (lex.next_member(first, key_at)) {
    const std::string group = lex.key();
    if (!groups.insert(group).second) lex.fail(key_at, "duplicate key " + quoted_short(group));
    const std::size_t at = lex.pos();
    if (lex.peek() != '{') lex.fail(at, "expected an object of numbers for " + quoted_short(group) + ", got " + lex.describe_value(at));
    lex.seek(at + 1);
    std::vector<std::pair<std::string, double>> values;
    std::set<std::string> names;
    bool inner_first = true;
    std::size_t name_at = 0;
    while (lex.next_member(inner_first, name_at)) {
      const std::string name = lex.key();
      if (!names.insert(name).second) lex.fail(name_at, "duplicate key " + quoted_short(name));
      const std::size_t value_at = lex.pos();
      const int c = lex.peek();
      if (c != '-' && !is_digit(c)) lex.fail(value_at, "expected a number for " + quoted_short(name) + ", got " + lex.describe_value(value_at));
      const std::string number(lex.read_number());
      const double x = std::strtod(number.c_str(), nullptr);
      if (!std::isfinite(x)) lex.fail(value_at, "the value of " + quoted_short(name) + " is not a finite double");
      values.emplace_back(name, x);
    }
    table.emplace_back(group, std::move(values));
  }
  return table;
}

SeriesDocument read_series_file(const std::string& path, const InputLimit& limit) {
  return read_series_json(read_input_file(path, limit), path);
}

NumberTable read_number_table_file(const std::string& path) {
  return read_number_table(read_input_file(path, {kMaxNumberTableBytes}), path);
}

std::string write_number_table(const NumberTable& table) {
  std::string out = "{";
  for (std::size_t g = 0; g < table.size(); ++g) {
    out += g ? ",\n " : "";
    append_quoted(out, table[g].first);
    out += ": {";
    const auto& values = table[g].second;
    for (std::size_t i = 0; i < values.size(); ++i) {
      if (i) out += ", ";
      append_quoted(out, values[i].first);
      char number[32];
      std::snprintf(number, sizeof number, "%.17g", values[i].second);
      out += ": ";
      out += number;
    }
    out += "}";
  }
  return out + "}\n";
}

}  // namespace deprit
