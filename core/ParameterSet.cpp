// Implementation of core/ParameterSet.hpp: parsing, validation, messages, TOML rendering.
#include "core/ParameterSet.hpp"

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <charconv>
#include <cmath>
#include <cstdlib>
#include <stdexcept>
#include <type_traits>

#include <fmt/format.h>

#include "core/Error.hpp"
#include "core/Version.hpp"

namespace granlc {

namespace {

template <class... Ts>
struct Overloaded : Ts... {
  using Ts::operator()...;
};
template <class... Ts>
Overloaded(Ts...) -> Overloaded<Ts...>;

std::string trim(const std::string& s) {
  const auto first = s.find_first_not_of(" \t\r\n");
  if (first == std::string::npos) return {};
  const auto last = s.find_last_not_of(" \t\r\n");
  return s.substr(first, last - first + 1);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// Shortest text that reads back to the same double ("0.6", "7", "1e-08").
std::string formatNumber(double v) { return fmt::format("{}", v); }

// The same, but always a TOML float ("7.0" rather than "7"; inf/nan spelt as TOML does).
std::string tomlFloat(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string s = formatNumber(v);
  if (s.find_first_of(".eE") == std::string::npos) s += ".0";
  return s;
}

std::string tomlString(const std::string& s) {
  std::string out = "\"";
  for (const char ch : s) {
    const auto c = static_cast<unsigned char>(ch);
    switch (ch) {
      case '"': out += "\\\""; break;
      case '\\': out += "\\\\"; break;
      case '\n': out += "\\n"; break;
      case '\t': out += "\\t"; break;
      case '\r': out += "\\r"; break;
      default:
        if (c < 0x20 || c == 0x7f) {
          out += fmt::format("\\u{:04X}", static_cast<unsigned>(c));
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string shown(const std::string& text) { return text.empty() ? std::string("\"\"") : text; }

std::string joined(const std::vector<std::string>& items, const char* sep = ", ") {
  std::string out;
  for (std::size_t i = 0; i < items.size(); ++i) {
    if (i) out += sep;
    out += items[i];
  }
  return out;
}

// A decimal number as people write it: optional sign, digits with an optional point, an
// optional exponent ("-1.5e-3"). No hexadecimal ("0x10"), no "inf"/"nan", no digit-less
// mantissa ("e5", "."), nothing after the number.
bool isDecimal(const std::string& t) {
  std::size_t i = 0;
  const auto digits = [&] {
    const std::size_t from = i;
    while (i < t.size() && std::isdigit(static_cast<unsigned char>(t[i]))) ++i;
    return i - from;
  };
  if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
  std::size_t mantissa = digits();
  if (i < t.size() && t[i] == '.') {
    ++i;
    mantissa += digits();
  }
  if (mantissa == 0) return false;
  if (i < t.size() && (t[i] == 'e' || t[i] == 'E')) {
    ++i;
    if (i < t.size() && (t[i] == '+' || t[i] == '-')) ++i;
    if (digits() == 0) return false;
  }
  return i == t.size();
}

// Strictly a finite decimal double that is 0 or of normal magnitude (>= DBL_MIN: a
// denormal such as 1e-320 has lost its precision and only feeds endless runs; "1e-400"
// underflows and is not zero either). `remark` says why a decimal text was refused.
struct ParsedNumber {
  bool ok = false;
  double value = 0.0;
  std::string remark;
};

ParsedNumber parseNumber(const std::string& text) {
  const std::string t = trim(text);
  if (!isDecimal(t)) return {false, 0.0, t.find_first_of("xX") != std::string::npos ? " (decimal only)" : ""};
  errno = 0;
  char* end = nullptr;
  const double d = std::strtod(t.c_str(), &end);
  if (end != t.c_str() + t.size()) return {};
  if (!std::isfinite(d)) return {false, 0.0, " (beyond the double range)"};
  if ((d != 0.0 && std::abs(d) < std::numeric_limits<double>::min()) || (d == 0.0 && errno == ERANGE))
    return {false, 0.0, " (0 or at least 2.2e-308 in magnitude)"};
  return {true, d, ""};
}

bool parseDouble(const std::string& text, double& v) {
  const ParsedNumber p = parseNumber(text);
  if (p.ok) v = p.value;
  return p.ok;
}

std::string numberRemark(const std::string& text) { return parseNumber(text).remark; }

bool parseInt(const std::string& text, int& v) {
  std::string t = trim(text);
  if (!t.empty() && t.front() == '+') t.erase(0, 1);
  if (t.empty()) return false;
  int out = 0;
  const auto [ptr, ec] = std::from_chars(t.data(), t.data() + t.size(), out);
  if (ec != std::errc() || ptr != t.data() + t.size()) return false;
  v = out;
  return true;
}

bool parseBool(const std::string& text, bool& v) {
  const std::string t = lower(trim(text));
  if (t == "true" || t == "1" || t == "yes") {
    v = true;
    return true;
  }
  if (t == "false" || t == "0" || t == "no") {
    v = false;
    return true;
  }
  return false;
}

std::vector<std::string> splitList(const std::string& text) {
  std::string t = trim(text);
  if (t.size() >= 2 && t.front() == '[' && t.back() == ']') t = trim(t.substr(1, t.size() - 2));
  std::vector<std::string> items;
  if (t.empty()) return items;
  std::size_t start = 0;
  while (true) {
    const auto comma = t.find(',', start);
    items.push_back(trim(t.substr(start, comma == std::string::npos ? std::string::npos
                                                                    : comma - start)));
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  return items;
}

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t subst = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, subst});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

bool validKey(const std::string& key) {
  if (key.empty() || !std::isalpha(static_cast<unsigned char>(key.front())) || key.back() == '-')
    return false;
  return std::all_of(key.begin(), key.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '-';
  });
}

// Text for "must be <allowed>" of each kind of parameter.
std::string allowedInt(const Parameter& p) {
  std::string s = p.even_only ? "an even integer" : "an integer";
  const bool unbounded = std::isinf(p.range.lo) && std::isinf(p.range.hi);
  return unbounded ? s : s + " " + p.range.describe();
}

std::string allowedNumber(const Parameter& p) {
  const bool unbounded = std::isinf(p.range.lo) && std::isinf(p.range.hi);
  return unbounded ? std::string("a finite decimal number") : "a decimal number " + p.range.describe();
}

std::string allowedList(const Parameter& p) {
  const bool unbounded = std::isinf(p.range.lo) && std::isinf(p.range.hi);
  return unbounded ? std::string("a comma-separated list of finite decimal numbers")
                   : "a comma-separated list of decimal numbers, each " + p.range.describe();
}

std::string allowedChoices(const Parameter& p) { return "one of " + joined(p.choices); }

const char* const kAllowedBool = "true or false (also yes/no, 1/0)";

void checkInt(const Parameter& p, int v, const std::string& got) {
  if (!p.range.contains(static_cast<double>(v)) || (p.even_only && v % 2 != 0))
    throw ParameterError(p.key, allowedInt(p), got);
}

void checkDouble(const Parameter& p, double v, const std::string& got) {
  if (!std::isfinite(v) && std::isinf(p.range.lo) && std::isinf(p.range.hi))
    throw ParameterError(p.key, allowedNumber(p), got);
  if (!p.range.contains(v)) throw ParameterError(p.key, p.range.describe(), got);
}

void checkList(const Parameter& p, const std::vector<double>& v, const std::string& got) {
  for (const double x : v)
    if (!std::isfinite(x) || !p.range.contains(x)) throw ParameterError(p.key, allowedList(p), got);
}

void checkString(const Parameter& p, const std::string& v, const std::string& got) {
  if (p.choices.empty()) return;
  if (std::find(p.choices.begin(), p.choices.end(), v) == p.choices.end())
    throw ParameterError(p.key, allowedChoices(p), got);
}

std::string listText(const std::vector<double>& v, const char* sep) {
  std::vector<std::string> items;
  items.reserve(v.size());
  for (const double x : v) items.push_back(formatNumber(x));
  return joined(items, sep);
}

}  // namespace

// ---------------------------------------------------------------- Range

bool Range::contains(double v) const {
  if (std::isnan(v)) return false;
  const bool lo_ok = lo_open ? v > lo : v >= lo;
  const bool hi_ok = hi_open ? v < hi : v <= hi;
  return lo_ok && hi_ok;
}

std::string Range::describe() const {
  const bool lo_inf = std::isinf(lo) && lo < 0;
  const bool hi_inf = std::isinf(hi) && hi > 0;
  if (lo_inf && hi_inf) return "any number";
  if (hi_inf) return (lo_open ? "> " : ">= ") + formatNumber(lo);
  if (lo_inf) return (hi_open ? "< " : "<= ") + formatNumber(hi);
  return fmt::format("in {}{}, {}{}", lo_open ? '(' : '[', formatNumber(lo), formatNumber(hi),
                     hi_open ? ')' : ']');
}

// ---------------------------------------------------------------- Parameter

void Parameter::setFromString(const std::string& text) const {
  std::visit(Overloaded{
                 [&](bool* b) {
                   bool v = false;
                   if (!parseBool(text, v)) throw ParameterError(key, kAllowedBool, shown(text));
                   *b = v;
                 },
                 [&](int* i) {
                   int v = 0;
                   if (!parseInt(text, v)) throw ParameterError(key, allowedInt(*this), shown(text));
                   checkInt(*this, v, text);
                   *i = v;
                 },
                 [&](double* d) {
                   double v = 0.0;
                   if (!parseDouble(text, v))
                     throw ParameterError(key, allowedNumber(*this) + numberRemark(text), shown(text));
                   checkDouble(*this, v, text);
                   *d = v;
                 },
                 [&](std::string* s) {
                   checkString(*this, text, shown(text));
                   *s = text;
                 },
                 [&](std::vector<double>* l) {
                   std::vector<double> v;
                   for (const std::string& item : splitList(text)) {
                     double x = 0.0;
                     if (!parseDouble(item, x))
                       throw ParameterError(key, allowedList(*this) + numberRemark(item), shown(text));
                     v.push_back(x);
                   }
                   checkList(*this, v, shown(text));
                   *l = std::move(v);
                 },
             },
             target);
}

void Parameter::check() const {
  std::visit(Overloaded{
                 [](bool*) {},
                 [&](int* i) { checkInt(*this, *i, valueString()); },
                 [&](double* d) { checkDouble(*this, *d, valueString()); },
                 [&](std::string* s) { checkString(*this, *s, shown(*s)); },
                 [&](std::vector<double>* l) { checkList(*this, *l, shown(valueString())); },
             },
             target);
}

std::string Parameter::valueString() const {
  return std::visit(Overloaded{
                        [](bool* b) { return std::string(*b ? "true" : "false"); },
                        [](int* i) { return std::to_string(*i); },
                        [](double* d) { return formatNumber(*d); },
                        [](std::string* s) { return *s; },
                        [](std::vector<double>* l) { return listText(*l, ","); },
                    },
                    target);
}

std::string Parameter::typeName() const {
  return std::visit(Overloaded{
                        [](bool*) { return std::string("bool"); },
                        [](int*) { return std::string("int"); },
                        [](double*) { return std::string("float"); },
                        [](std::string*) { return std::string("string"); },
                        [](std::vector<double>*) { return std::string("list"); },
                    },
                    target);
}

// ---------------------------------------------------------------- ParameterSet

Parameter& ParameterSet::push(Parameter p) {
  if (!validKey(p.key))
    throw std::logic_error("ParameterSet(" + command_ + "): invalid parameter key '" + p.key +
                           "' (kebab-case: letters, digits and '-')");
  if (p.key == "command")
    throw std::logic_error("ParameterSet(" + command_ + "): parameter key 'command' is reserved");
  if (find(p.key) != nullptr)
    throw std::logic_error("ParameterSet(" + command_ + "): duplicate parameter key '" + p.key + "'");
  p.default_text = p.valueString();
  params_.push_back(std::move(p));
  return params_.back();
}

Parameter& ParameterSet::add(const std::string& key, double& v, const std::string& unit,
                             const std::string& help, Range r) {
  Parameter p;
  p.key = key;
  p.unit = unit;
  p.help = help;
  p.target = &v;
  p.range = r;
  return push(std::move(p));
}

Parameter& ParameterSet::add(const std::string& key, int& v, const std::string& unit,
                             const std::string& help, Range r) {
  Parameter p;
  p.key = key;
  p.unit = unit;
  p.help = help;
  p.target = &v;
  p.range = r;
  return push(std::move(p));
}

Parameter& ParameterSet::add(const std::string& key, bool& v, const std::string& help) {
  Parameter p;
  p.key = key;
  p.help = help;
  p.target = &v;
  return push(std::move(p));
}

Parameter& ParameterSet::add(const std::string& key, std::string& v, const std::string& help,
                             std::vector<std::string> choices) {
  Parameter p;
  p.key = key;
  p.help = help;
  p.target = &v;
  p.choices = std::move(choices);
  return push(std::move(p));
}

Parameter& ParameterSet::add(const std::string& key, std::vector<double>& v,
                             const std::string& unit, const std::string& help, Range r) {
  Parameter p;
  p.key = key;
  p.unit = unit;
  p.help = help;
  p.target = &v;
  p.range = r;
  return push(std::move(p));
}

const Parameter* ParameterSet::find(const std::string& key) const {
  for (const Parameter& p : params_)
    if (p.key == key) return &p;
  return nullptr;
}

void ParameterSet::set(const std::string& key, const std::string& text) const {
  if (const Parameter* p = find(key)) {
    p->setFromString(text);
    return;
  }
  std::string hint;
  if (params_.empty()) {
    hint = " (it takes no parameters)";
  } else {
    const Parameter* best = nullptr;
    std::size_t best_d = 0;
    for (const Parameter& p : params_) {
      const std::size_t d = editDistance(lower(key), lower(p.key));
      if (best == nullptr || d < best_d) {
        best = &p;
        best_d = d;
      }
    }
    const std::size_t tolerance = std::max<std::size_t>(2, key.size() / 3);
    if (best_d <= tolerance) {
      hint = " (did you mean '" + best->key + "'?)";
    } else {
      std::vector<std::string> keys;
      for (const Parameter& p : params_) keys.push_back(p.key);
      hint = " (known parameters: " + joined(keys) + ")";
    }
  }
  throw InputError("unknown parameter '" + key + "' for command " + command_ + hint);
}

void ParameterSet::checkAll() const {
  for (const Parameter& p : params_) p.check();
}

std::string ParameterSet::toToml() const {
  std::string out = fmt::format(
      "# granlc {} configuration (granlc {}).\n"
      "# Re-run with: granlc {} --config FILE\n",
      command_, kVersion, command_);
  for (const Parameter& p : params_) {
    std::string help = p.help;
    std::replace(help.begin(), help.end(), '\n', ' ');
    std::string comment = "# " + help;
    if (!p.unit.empty()) comment += " [" + p.unit + "]";
    const bool numeric = !std::holds_alternative<bool*>(p.target) &&
                         !std::holds_alternative<std::string*>(p.target);
    const bool unbounded = std::isinf(p.range.lo) && std::isinf(p.range.hi);
    if (numeric && !(unbounded && std::holds_alternative<double*>(p.target))) {
      std::string allowed = std::holds_alternative<int*>(p.target)
                                ? allowedInt(p)
                                : (std::holds_alternative<double*>(p.target) ? allowedNumber(p)
                                                                             : allowedList(p));
      comment += "; " + allowed;
    } else if (!p.choices.empty()) {
      comment += "; " + allowedChoices(p);
    }
    const std::string value = std::visit(
        Overloaded{
            [](bool* b) { return std::string(*b ? "true" : "false"); },
            [](int* i) { return std::to_string(*i); },
            [](double* d) { return tomlFloat(*d); },
            [](std::string* s) { return tomlString(*s); },
            [](std::vector<double>* l) {
              std::vector<std::string> items;
              for (const double x : *l) items.push_back(tomlFloat(x));
              std::string arr("[");  // (not "[" + ...: GCC 12 -Wrestrict false positive)
              arr.append(joined(items)).append("]");
              return arr;
            },
        },
        p.target);
    out += "\n" + comment + "\n" + p.key + " = " + value + "\n";
  }
  return out;
}

}  // namespace granlc
