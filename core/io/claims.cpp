#include "core/io/claims.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>

#include "core/model/message_text.h"
#include "core/model/types.h"

namespace dal {

namespace {

using text::trim;

using text::finiteNumber;

/// Half a unit of the last digit written: "5171" 0.5, "0.407" 0.0005, "1.24e-6" 0.005e-6.
double halfLastDigit(const std::string& s) {
  const size_t e = s.find_first_of("eE");
  const std::string mant = s.substr(0, e);
  const int exp10 = e == std::string::npos ? 0 : std::atoi(s.c_str() + e + 1);
  const size_t dot = mant.find('.');
  const int decimals = dot == std::string::npos ? 0 : static_cast<int>(mant.size() - dot - 1);
  return 0.5 * std::pow(10.0, exp10 - decimals);
}

}  // namespace

std::pair<size_t, size_t> claimOperator(const std::string& body) {
  // A measure's condition (first_t(scale < 1)) is inside its brackets.
  int depth = 0;
  for (size_t eq = 0; eq < body.size(); ++eq) {
    const char c = body[eq];
    if (c == '(') ++depth;
    if (c == ')') --depth;
    if (depth == 0 && (c == '=' || c == '<' || c == '>'))
      return {eq, c != '=' && eq + 1 < body.size() && body[eq + 1] == '=' ? 2 : 1};
  }
  return {std::string::npos, 0};
}

namespace {

/// Where `lhs` splits into two terms (a '-' or '/' outside brackets, between blanks as
/// written: "a - c1.a"), npos when it is one term.
size_t combineAt(const std::string& lhs) {
  int depth = 0;
  for (size_t i = 1; i + 1 < lhs.size(); ++i) {
    if (lhs[i] == '(') ++depth;
    if (lhs[i] == ')') --depth;
    if (depth == 0 && (lhs[i] == '-' || lhs[i] == '/') && lhs[i - 1] == ' ' && lhs[i + 1] == ' ') return i;
  }
  return std::string::npos;
}

/// "c2.metric" -> 2, "metric"; "metric" -> 0. Returns the failure, or "".
std::string readTerm(std::string t, int& comparison, std::string& metric, const std::string& context) {
  comparison = 0;
  if (t.size() > 2 && t[0] == 'c' && std::isdigit(static_cast<unsigned char>(t[1]))) {
    const size_t dot = t.find('.');
    if (dot == std::string::npos) return "expected cN.metric";
    comparison = std::atoi(t.c_str() + 1);
    t = t.substr(dot + 1);
    if (comparison < 1) return "comparisons are numbered from 1";
  }
  metric = t;
  if (metric.empty()) return "no metric";
  parseMeasure(metric, context);  // a malformed measure throws here, at load
  return "";
}

}  // namespace

Claim parseClaim(const std::string& body, const std::string& context) {
  Claim c;
  c.text = "{{" + body + "}}";
  auto fail = [&](const std::string& why) -> Claim { throw Error(context + ": " + why); };
  const auto [eq, len] = claimOperator(body);
  if (eq == std::string::npos) return fail("expected {{metric = value}} (or <, <=, >, >=)");
  c.op = body.substr(eq, len);
  std::string lhs = trim(body.substr(0, eq)), rhs = trim(body.substr(eq + c.op.size()));
  if (const size_t colon = lhs.find(':'); colon != std::string::npos) {
    c.scene = trim(lhs.substr(0, colon));
    lhs = trim(lhs.substr(colon + 1));
    if (c.scene.empty()) return fail("empty scene name before ':'");
  }
  if (const size_t k = combineAt(lhs); k != std::string::npos) {
    c.combine = lhs[k];
    if (c.op != "=") return fail("a difference or ratio is claimed with =");
    if (const std::string why = readTerm(trim(lhs.substr(k + 1)), c.other_comparison, c.other_metric, context); !why.empty())
      return fail(why);
    lhs = trim(lhs.substr(0, k));
  }
  if (const std::string why = readTerm(lhs, c.comparison, c.metric, context); !why.empty()) return fail(why);
  std::string tol;
  if (const size_t t = rhs.find('~'); t != std::string::npos) {
    if (c.op != "=") return fail("a bound takes no tolerance");
    tol = trim(rhs.substr(t + 1));
    rhs = trim(rhs.substr(0, t));
  }
  c.shown = rhs;
  if (!finiteNumber(rhs, c.value)) return fail("\"" + rhs + "\" is not a number");
  if (tol.empty()) {
    c.tolerance = halfLastDigit(rhs);
  } else if (tol.back() == '%') {
    double p = 0;
    if (!finiteNumber(tol.substr(0, tol.size() - 1), p) || p < 0) return fail("bad tolerance \"" + tol + "\"");
    c.tolerance = std::abs(c.value) * p / 100;
  } else if (!finiteNumber(tol, c.tolerance) || c.tolerance < 0) {
    return fail("bad tolerance \"" + tol + "\"");
  }
  return c;
}

namespace {

template <class F>
void eachClaim(const std::string& text, F&& f) {
  size_t pos = 0;
  while ((pos = text.find("{{", pos)) != std::string::npos) {
    const size_t end = text.find("}}", pos + 2);
    if (end == std::string::npos) break;
    f(pos, end + 2, text.substr(pos + 2, end - pos - 2));
    pos = end + 2;
  }
}

}  // namespace

bool Claim::holds(double measured) const {
  if (!std::isfinite(measured)) return false;
  if (op == "<") return measured < value;
  if (op == "<=") return measured <= value;
  if (op == ">") return measured > value;
  if (op == ">=") return measured >= value;
  // A little slack for the decimal-to-binary rounding of the written value itself.
  return std::abs(measured - value) <= tolerance * (1 + 1e-9) + 1e-300;
}

std::vector<int> claimRuns(const Claim& c) {
  std::vector<int> out;
  auto add = [&](int k) {
    if (k >= 0 && std::find(out.begin(), out.end(), k) == out.end()) out.push_back(k);
  };
  auto term = [&](int k, const std::string& metric) {
    add(k);
    if (const auto m = parseMeasure(metric, c.text)) add(m->other);
  };
  term(c.comparison, c.metric);
  if (c.combine) term(c.other_comparison, c.other_metric);
  return out;
}

bool claimReadsSamples(const Claim& c) {
  return parseMeasure(c.metric, c.text) || (c.combine && parseMeasure(c.other_metric, c.text));
}

double claimValue(const Claim& c, const std::function<ClaimRun(int)>& run) {
  auto term = [&](int k, const std::string& metric) {
    const ClaimRun r = run(k);
    if (const auto m = parseMeasure(metric, c.text)) {
      const RecordedRun self{r.scene, r.samples};
      if (m->other < 0) return evaluateMeasure(*m, self, nullptr);
      const ClaimRun o = run(m->other);
      const RecordedRun other{o.scene, o.samples};
      return evaluateMeasure(*m, self, &other);
    }
    if (!r.metrics) throw Error(c.text + ": no metrics of the run");
    const auto it = r.metrics->find(metric);
    if (it == r.metrics->end()) throw Error("the run has no metric " + metric);
    return it->second;
  };
  const double a = term(c.comparison, c.metric);
  if (!c.combine) return a;
  const double b = term(c.other_comparison, c.other_metric);
  return c.combine == '-' ? a - b : a / b;
}

std::vector<Claim> findClaims(const std::string& text, const std::string& where) {
  std::vector<Claim> out;
  eachClaim(text, [&](size_t, size_t, const std::string& body) { out.push_back(parseClaim(body, where + ": claim {{" + body + "}}")); });
  if (const size_t open = text.rfind("{{"); open != std::string::npos && text.find("}}", open) == std::string::npos)
    throw Error(where + ": claim opened with {{ and never closed");
  return out;
}

std::string showClaims(const std::string& text) {
  std::string out;
  size_t last = 0;
  eachClaim(text, [&](size_t a, size_t b, const std::string& body) {
    out += text.substr(last, a - last);
    const auto [eq, len] = claimOperator(body);
    std::string rhs = eq == std::string::npos ? body : trim(body.substr(eq + len));
    if (const size_t t = rhs.find('~'); t != std::string::npos) rhs = trim(rhs.substr(0, t));
    out += rhs;
    last = b;
  });
  return out + text.substr(last);
}

}  // namespace dal
