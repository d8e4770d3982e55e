// Tests of core/ParameterSet: ranges, parsing, validation messages, TOML rendering.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

#include <toml++/toml.h>

#include "cli/driver/ConfigBinder.hpp"
#include "core/Error.hpp"
#include "core/ParameterSet.hpp"

using granlc::InputError;
using granlc::Parameter;
using granlc::ParameterError;
using granlc::ParameterSet;
using granlc::Range;

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// A configuration struct with one field of every kind, described like a real command's.
struct Sample {
  double phi = 0.6;
  int L = 8;
  bool verbose = false;
  std::string method = "cvode";
  std::string label = "plain";
  std::vector<double> alphas{2.0, 5.0};
  double shift = -0.5;

  void describe(ParameterSet& ps) {
    ps.add("phi", phi, "1", "volume fraction", Range::open(0.0, 1.0));
    ps.add("L", L, "1", "truncation degree", Range::atLeast(2)).even_only = true;
    ps.add("verbose", verbose, "print more");
    ps.add("method", method, "steady-state method", {"cvode", "kinsol"});
    ps.add("label", label, "free text");
    ps.add("alphas", alphas, "1", "aspect ratios", Range::atLeast(1.0));
    ps.add("shift", shift, "strain", "strain offset");
  }
};

// Runs `f`, expects a ParameterError, returns its message.
template <class F>
std::string parameterErrorOf(F&& f) {
  try {
    f();
  } catch (const ParameterError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no ParameterError thrown";
  return {};
}

template <class F>
std::string inputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no InputError thrown";
  return {};
}

}  // namespace

TEST(Range, Describe) {
  EXPECT_EQ(Range::open(0, 1).describe(), "in (0, 1)");
  EXPECT_EQ(Range::positive().describe(), "> 0");
  EXPECT_EQ(Range::atLeast(2).describe(), ">= 2");
  EXPECT_EQ(Range::closed(1.5, 7).describe(), "in [1.5, 7]");
  EXPECT_EQ(Range::nonnegative().describe(), ">= 0");
  EXPECT_EQ(Range::above(-1).describe(), "> -1");
  EXPECT_EQ((Range{-kInf, 3.0, false, true}).describe(), "< 3");
  EXPECT_EQ((Range{-kInf, 3.0, false, false}).describe(), "<= 3");
  EXPECT_EQ((Range{0.0, 1.0, false, true}).describe(), "in [0, 1)");
  EXPECT_EQ((Range{1e-8, 2.5e6, true, false}).describe(), "in (1e-08, 2500000]");
}

TEST(Range, Contains) {
  const Range open = Range::open(0, 1);
  EXPECT_FALSE(open.contains(0.0));
  EXPECT_TRUE(open.contains(0.5));
  EXPECT_FALSE(open.contains(1.0));
  const Range closed = Range::closed(0, 1);
  EXPECT_TRUE(closed.contains(0.0));
  EXPECT_TRUE(closed.contains(1.0));
  EXPECT_FALSE(closed.contains(1.0000001));
  EXPECT_TRUE(Range::any().contains(-1e300));
  EXPECT_FALSE(Range::any().contains(std::nan("")));
  EXPECT_FALSE(Range::positive().contains(kInf));
}

TEST(Parameter, TypeNamesAndDefaultText) {
  Sample s;
  ParameterSet ps("solve");
  s.describe(ps);
  EXPECT_EQ(ps.find("phi")->typeName(), "float");
  EXPECT_EQ(ps.find("L")->typeName(), "int");
  EXPECT_EQ(ps.find("verbose")->typeName(), "bool");
  EXPECT_EQ(ps.find("method")->typeName(), "string");
  EXPECT_EQ(ps.find("alphas")->typeName(), "list");
  // default_text is the value at describe() time and does not follow later changes.
  EXPECT_EQ(ps.find("phi")->default_text, "0.6");
  ps.set("phi", "0.3");
  EXPECT_EQ(ps.find("phi")->default_text, "0.6");
  EXPECT_EQ(ps.find("phi")->valueString(), "0.3");
  EXPECT_EQ(ps.find("missing"), nullptr);
  EXPECT_EQ(ps.command(), "solve");
}

TEST(Parameter, Bool) {
  Sample s;
  ParameterSet ps("solve");
  s.describe(ps);
  for (const char* t : {"true", "1", "yes", "TRUE", "Yes"}) {
    s.verbose = false;
    ps.set("verbose", t);
    EXPECT_TRUE(s.verbose) << t;
  }
  for (const char* t : {"false", "0", "no", "False"}) {
    s.verbose = true;
    ps.set("verbose", t);
    EXPECT_FALSE(s.verbose) << t;
  }
  const std::string msg = parameterErrorOf([&] { ps.set("verbose", "maybe"); });
  EXPECT_NE(msg.find("verbose: must be"), std::string::npos) << msg;
  EXPECT_NE(msg.find("got maybe"), std::string::npos) << msg;
}

TEST(Parameter, IntegerEvenOnly) {
  Sample s;
  ParameterSet ps("solve");
  s.describe(ps);
  ps.set("L", "12");
  EXPECT_EQ(s.L, 12);
  ps.set("L", "+4");
  EXPECT_EQ(s.L, 4);
  EXPECT_EQ(parameterErrorOf([&] { ps.set("L", "7"); }), "L: must be an even integer >= 2, got 7");
  EXPECT_EQ(s.L, 4) << "a rejected value must not be stored";
  for (const char* bad : {"2.5", "8.0", "abc", "", "1e3", "99999999999", "0", "-2"}) {
    const std::string msg = parameterErrorOf([&] { ps.set("L", bad); });
    EXPECT_EQ(msg.rfind("L: must be an even integer >= 2, got ", 0), 0u) << bad << ": " << msg;
  }
  EXPECT_EQ(s.L, 4);
}

TEST(Parameter, IntegerPlain) {
  int n = 3;
  ParameterSet ps("x");
  ps.add("n", n, "1", "count", Range::closed(1, 10));
  ps.set("n", "7");
  EXPECT_EQ(n, 7);
  EXPECT_EQ(parameterErrorOf([&] { ps.set("n", "11"); }), "n: must be an integer in [1, 10], got 11");
  int m = 0;
  ParameterSet any("x");
  any.add("m", m, "1", "anything");
  any.set("m", "-123");
  EXPECT_EQ(m, -123);
  EXPECT_EQ(parameterErrorOf([&] { any.set("m", "x"); }), "m: must be an integer, got x");
}

TEST(Parameter, Double) {
  Sample s;
  ParameterSet ps("solve");
  s.describe(ps);
  ps.set("phi", "0.25");
  EXPECT_DOUBLE_EQ(s.phi, 0.25);
  ps.set("phi", " 5e-1 ");
  EXPECT_DOUBLE_EQ(s.phi, 0.5);
  // The header's own example message.
  EXPECT_EQ(parameterErrorOf([&] { ps.set("phi", "1.2"); }), "phi: must be in (0, 1), got 1.2");
  for (const char* bad : {"0.3x", "", "abc", "nan", "inf", "0.3 0.4"}) {
    const std::string msg = parameterErrorOf([&] { ps.set("phi", bad); });
    EXPECT_EQ(msg.rfind("phi: must be", 0), 0u) << bad << ": " << msg;
    EXPECT_NE(msg.find("(0, 1)"), std::string::npos) << msg;
  }
  EXPECT_DOUBLE_EQ(s.phi, 0.5);
  ps.set("shift", "-2.5");
  EXPECT_DOUBLE_EQ(s.shift, -2.5);
  EXPECT_THROW(ps.set("shift", "inf"), ParameterError);
}

TEST(Parameter, StringChoices) {
  Sample s;
  ParameterSet ps("solve");
  s.describe(ps);
  ps.set("method", "kinsol");
  EXPECT_EQ(s.method, "kinsol");
  const std::string msg = parameterErrorOf([&] { ps.set("method", "euler"); });
  EXPECT_EQ(msg.rfind("method: must be", 0), 0u) << msg;
  EXPECT_NE(msg.find("cvode"), std::string::npos) << msg;
  EXPECT_NE(msg.find("kinsol"), std::string::npos) << msg;
  EXPECT_NE(msg.find("euler"), std::string::npos) << msg;
  EXPECT_EQ(s.method, "kinsol");
  ps.set("label", "anything at all, \"quoted\"");
  EXPECT_EQ(s.label, "anything at all, \"quoted\"");
}

TEST(Parameter, ListOfDoubles) {
  Sample s;
  ParameterSet ps("solve");
  s.describe(ps);
  ps.set("alphas", "1, 2.5,3");
  EXPECT_EQ(s.alphas, (std::vector<double>{1.0, 2.5, 3.0}));
  ps.set("alphas", "[4,5]");
  EXPECT_EQ(s.alphas, (std::vector<double>{4.0, 5.0}));
  ps.set("alphas", "7");
  EXPECT_EQ(s.alphas, (std::vector<double>{7.0}));
  ps.set("alphas", "");
  EXPECT_TRUE(s.alphas.empty());
  for (const char* bad : {"1,,2", "1,x", "0.5,2", "1;2", "2,"}) {
    const std::string msg = parameterErrorOf([&] { ps.set("alphas", bad); });
    EXPECT_EQ(msg.rfind("alphas: must be", 0), 0u) << bad << ": " << msg;
  }
  EXPECT_TRUE(s.alphas.empty());
}

TEST(ParameterSet, UnknownKeySuggestsClosest) {
  double xy = 1.0, other = 2.0;
  ParameterSet ps("solve");
  ps.add("xy", xy, "1", "a value");
  ps.add("tail-tol", other, "1", "tail tolerance", Range::positive());
  EXPECT_EQ(inputErrorOf([&] { ps.set("xyz", "1"); }),
            "unknown parameter 'xyz' for command solve (did you mean 'xy'?)");
  EXPECT_NE(inputErrorOf([&] { ps.set("tail_tol", "1"); }).find("did you mean 'tail-tol'"),
            std::string::npos);
  // Nothing close: the message lists the known keys instead.
  const std::string far = inputErrorOf([&] { ps.set("completely-different", "1"); });
  EXPECT_NE(far.find("'completely-different'"), std::string::npos) << far;
  EXPECT_NE(far.find("xy"), std::string::npos) << far;
  EXPECT_NE(far.find("tail-tol"), std::string::npos) << far;
  // Not a ParameterError: the key, not the value, is wrong.
  try {
    ps.set("xyz", "1");
  } catch (const ParameterError&) {
    ADD_FAILURE() << "unknown key must not be a ParameterError";
  } catch (const InputError&) {
  }
}

TEST(ParameterSet, RejectsBadOrDuplicateKeys) {
  double a = 0, b = 0, c = 0, d = 0, e = 0;
  ParameterSet ps("solve");
  ps.add("tail-tol", a, "1", "ok");
  EXPECT_THROW(ps.add("tail-tol", b, "1", "again"), std::logic_error);
  EXPECT_THROW(ps.add("tail_tol", c, "1", "underscore"), std::logic_error);
  EXPECT_THROW(ps.add("", d, "1", "empty"), std::logic_error);
  EXPECT_THROW(ps.add("command", e, "1", "reserved"), std::logic_error);
  EXPECT_THROW(ps.add("-x", e, "1", "leading dash"), std::logic_error);
  EXPECT_EQ(ps.all().size(), 1u);
}

TEST(ParameterSet, CheckAllSeesDirectAssignments) {
  Sample s;
  ParameterSet ps("solve");
  s.describe(ps);
  EXPECT_NO_THROW(ps.checkAll());
  s.L = 9;
  EXPECT_EQ(parameterErrorOf([&] { ps.checkAll(); }), "L: must be an even integer >= 2, got 9");
  s.L = 8;
  s.method = "other";
  EXPECT_THROW(ps.checkAll(), ParameterError);
  s.method = "cvode";
  s.alphas = {2.0, 0.5};
  EXPECT_THROW(ps.checkAll(), ParameterError);
  s.alphas = {2.0};
  s.phi = std::nan("");
  EXPECT_THROW(ps.checkAll(), ParameterError);
  s.phi = 0.5;
  EXPECT_NO_THROW(ps.checkAll());
}

TEST(ParameterSet, ValueStringRoundTrips) {
  Sample s;
  s.phi = 0.1 + 0.2;  // not exactly representable in short decimal
  s.alphas = {1.0 + 1.0 / 3.0, 2.0, 1e12};
  s.shift = -1e300;
  s.verbose = true;
  ParameterSet ps("solve");
  s.describe(ps);
  Sample t;
  ParameterSet pt("solve");
  t.describe(pt);
  for (const Parameter& p : ps.all()) pt.set(p.key, p.valueString());
  EXPECT_EQ(t.phi, s.phi);
  EXPECT_EQ(t.L, s.L);
  EXPECT_EQ(t.verbose, s.verbose);
  EXPECT_EQ(t.method, s.method);
  EXPECT_EQ(t.alphas, s.alphas);
  EXPECT_EQ(t.shift, s.shift);
}

TEST(ParameterSet, TomlIsCommentedAndReReadable) {
  Sample s;
  s.phi = 0.1 + 0.2;
  s.L = 16;
  s.verbose = true;
  s.method = "kinsol";
  s.label = "with \"quotes\", a \\ backslash,\ttab and\nnewline";
  s.alphas = {1.0, 2.5, 1.0 + 1.0 / 3.0};
  s.shift = 7.0;  // integral value of a float parameter
  ParameterSet ps("solve");
  s.describe(ps);
  const std::string text = ps.toToml();

  // Valid TOML with native types.
  const toml::table table = toml::parse(std::string_view(text), std::string_view("generated"));
  EXPECT_TRUE(table["phi"].is_floating_point());
  EXPECT_TRUE(table["shift"].is_floating_point()) << "7 must be written as a float";
  EXPECT_TRUE(table["L"].is_integer());
  EXPECT_TRUE(table["verbose"].is_boolean());
  EXPECT_TRUE(table["method"].is_string());
  EXPECT_TRUE(table["alphas"].is_array());
  EXPECT_EQ(table.size(), ps.all().size());

  // Every parameter is preceded by a comment holding its help text and unit.
  for (const Parameter& p : ps.all()) {
    const auto at = text.find("\n" + p.key + " = ");
    ASSERT_NE(at, std::string::npos) << p.key;
    const auto lineStart = text.rfind('\n', at - 1);
    const std::string comment = text.substr(lineStart + 1, at - lineStart - 1);
    EXPECT_EQ(comment.rfind("# ", 0), 0u) << comment;
    EXPECT_NE(comment.find(p.help), std::string::npos) << comment;
    if (!p.unit.empty()) {
      EXPECT_NE(comment.find("[" + p.unit + "]"), std::string::npos) << comment;
    }
  }

  // Read back into a fresh struct through the same loader the CLI uses.
  Sample t;
  ParameterSet pt("solve");
  t.describe(pt);
  granlc::cli::ConfigBinder(pt).applyText(text, "generated.toml");
  EXPECT_EQ(t.phi, s.phi);
  EXPECT_EQ(t.L, s.L);
  EXPECT_EQ(t.verbose, s.verbose);
  EXPECT_EQ(t.method, s.method);
  EXPECT_EQ(t.label, s.label);
  EXPECT_EQ(t.alphas, s.alphas);
  EXPECT_EQ(t.shift, s.shift);
  EXPECT_EQ(pt.toToml(), text);
}

TEST(ParameterSet, EmptyListInToml) {
  std::vector<double> v;
  ParameterSet ps("x");
  ps.add("values", v, "1", "some values");
  const std::string text = ps.toToml();
  const toml::table table = toml::parse(std::string_view(text));
  ASSERT_TRUE(table["values"].is_array());
  EXPECT_TRUE(table["values"].as_array()->empty());
}
