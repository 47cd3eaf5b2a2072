#include "granflow/units.hpp"

#include <charconv>
#include <cmath>
#include <map>
#include <stdexcept>

namespace granflow {

std::string Dimension::str() const {
  static const char* base[4] = {"m", "kg", "s", "K"};
  std::string s;
  for (int i = 0; i < 4; ++i) {
    if (exp[static_cast<std::size_t>(i)] == 0) continue;
    if (!s.empty()) s += " ";
    s += base[i];
    if (exp[static_cast<std::size_t>(i)] != 1) s += "^" + std::to_string(exp[static_cast<std::size_t>(i)]);
  }
  return s.empty() ? "1" : s;
}

namespace {

// A unit: its factor to SI and its exponents of m, kg, s and K.
Unit unit_of(double f, int L, int M, int T, int K = 0) { return Unit{f, Dimension{{L, M, T, K}}}; }

const std::map<std::string, Unit, std::less<>>& symbols() {
  static const std::map<std::string, Unit, std::less<>> table{
      {"m", unit_of(1, 1, 0, 0)},       {"g", unit_of(1e-3, 0, 1, 0)},       {"s", unit_of(1, 0, 0, 1)},
      {"K", unit_of(1, 0, 0, 0, 1)},    {"Hz", unit_of(1, 0, 0, -1)},        {"N", unit_of(1, 1, 1, -2)},
      {"Pa", unit_of(1, -1, 1, -2)},    {"J", unit_of(1, 2, 1, -2)},         {"W", unit_of(1, 2, 1, -3)},
      {"bar", unit_of(1e5, -1, 1, -2)}, {"atm", unit_of(101325, -1, 1, -2)}, {"min", unit_of(60, 0, 0, 1)},
      {"h", unit_of(3600, 0, 0, 1)},    {"rad", unit_of(1, 0, 0, 0)},        {"deg", unit_of(M_PI / 180, 0, 0, 0)},
      {"%", unit_of(0.01, 0, 0, 0)},    {"L", unit_of(1e-3, 3, 0, 0)},       {"1", unit_of(1, 0, 0, 0)},
  };
  return table;
}

const std::map<std::string, double, std::less<>>& prefixes() {
  static const std::map<std::string, double, std::less<>> table{
      {"p", 1e-12}, {"n", 1e-9}, {"u", 1e-6}, {"\xC2\xB5", 1e-6}, {"\xCE\xBC", 1e-6},
      {"m", 1e-3},  {"c", 1e-2}, {"k", 1e3},  {"M", 1e6},         {"G", 1e9}};
  return table;
}

bool lookup_symbol(std::string_view sym, Unit& out) {
  const auto& t = symbols();
  if (auto it = t.find(sym); it != t.end()) {
    out = it->second;
    return true;
  }
  for (const auto& [p, f] : prefixes()) {
    if (sym.size() > p.size() && sym.substr(0, p.size()) == p) {
      auto it = t.find(sym.substr(p.size()));
      if (it != t.end() && it->first != "1" && it->first != "%" && it->first != "deg" && it->first != "min" &&
          it->first != "h") {
        out = it->second;
        out.factor *= f;
        return true;
      }
    }
  }
  return false;
}

}  // namespace

Unit parse_unit(std::string_view text) {
  Unit total;
  std::size_t i = 0;
  bool divide_next = false;
  bool expect_term = true;
  auto fail = [&](const std::string& why) {
    throw std::invalid_argument("bad unit '" + std::string(text) + "': " + why);
  };
  while (i < text.size()) {
    char c = text[i];
    if (c == ' ' || c == '\t' || c == '*') {
      ++i;
      continue;
    }
    if (c == '/') {
      if (divide_next) fail("two '/' in a row");
      divide_next = true;
      ++i;
      continue;
    }
    // A symbol: letters, the micro sign, '%' or the number 1.
    std::size_t start = i;
    while (i < text.size() && text[i] != ' ' && text[i] != '\t' && text[i] != '*' && text[i] != '/' && text[i] != '^')
      ++i;
    std::string_view sym = text.substr(start, i - start);
    int power = 1;
    if (i < text.size() && text[i] == '^') {
      ++i;
      std::size_t pstart = i;
      if (i < text.size() && (text[i] == '-' || text[i] == '+')) ++i;
      while (i < text.size() && text[i] >= '0' && text[i] <= '9') ++i;
      std::string_view ptxt = text.substr(pstart, i - pstart);
      if (ptxt.empty() || ptxt == "-" || ptxt == "+") fail("exponent after '^' must be an integer");
      if (ptxt[0] == '+') ptxt.remove_prefix(1);
      auto r = std::from_chars(ptxt.data(), ptxt.data() + ptxt.size(), power);
      if (r.ec != std::errc() || power < -12 || power > 12) fail("exponent out of range");
    }
    Unit u;
    if (!lookup_symbol(sym, u)) {
      fail("unknown unit symbol '" + std::string(sym) +
           "' (known: m g s K Hz N Pa J W bar atm min h rad deg % L, with prefixes p n u m c k M G)");
    }
    if (divide_next) power = -power;
    divide_next = false;
    expect_term = false;
    total.factor *= std::pow(u.factor, power);
    for (std::size_t d = 0; d < 4; ++d) total.dim.exp[d] += u.dim.exp[d] * power;
  }
  if (divide_next) fail("'/' without a unit after it");
  (void)expect_term;
  return total;
}

bool parse_number(std::string_view t, double& out) {
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
  if (!t.empty() && t.front() == '+') t.remove_prefix(1);
  if (t.empty()) return false;
  // Only decimal notation: digits, sign, point, exponent. No hex, inf or nan.
  for (char c : t)
    if (!((c >= '0' && c <= '9') || c == '.' || c == '-' || c == '+' || c == 'e' || c == 'E')) return false;
  auto r = std::from_chars(t.data(), t.data() + t.size(), out, std::chars_format::general);
  return r.ec == std::errc() && r.ptr == t.data() + t.size() && std::isfinite(out);
}

Quantity parse_quantity(std::string_view text) {
  std::string_view t = text;
  while (!t.empty() && (t.front() == ' ' || t.front() == '\t')) t.remove_prefix(1);
  while (!t.empty() && (t.back() == ' ' || t.back() == '\t')) t.remove_suffix(1);
  // The number is the longest prefix made of number characters; an 'e' is
  // part of it only when followed by a digit or sign (so "5 e" is not "5e").
  std::size_t n = 0;
  while (n < t.size()) {
    const char c = t[n];
    const bool digit_or_sign = (c >= '0' && c <= '9') || c == '.' ||
                               ((c == '-' || c == '+') && (n == 0 || t[n - 1] == 'e' || t[n - 1] == 'E'));
    const bool exponent = (c == 'e' || c == 'E') && n > 0 && n + 1 < t.size() &&
                          ((t[n + 1] >= '0' && t[n + 1] <= '9') || t[n + 1] == '-' || t[n + 1] == '+');
    if (!digit_or_sign && !exponent) break;
    ++n;
  }
  Quantity q;
  if (n == 0 || !parse_number(t.substr(0, n), q.value))
    throw std::invalid_argument("'" + std::string(text) + "' is not a number (expected e.g. 55e-6, 55 um, 1 bar)");
  std::string_view rest = t.substr(n);
  while (!rest.empty() && (rest.front() == ' ' || rest.front() == '\t')) rest.remove_prefix(1);
  q.unit_text = std::string(rest);
  q.unit = parse_unit(rest);
  if (!std::isfinite(q.si())) throw std::invalid_argument("'" + std::string(text) + "' overflows in SI units");
  return q;
}

}  // namespace granflow
