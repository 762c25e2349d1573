#include "sweep/format.hpp"

#include <cmath>
#include <iomanip>
#include <sstream>

namespace obsctl::sweep {
namespace {

std::string number(double v, int precision = 4) {
  if (!std::isfinite(v)) return v > 0 ? "inf" : "-";
  std::ostringstream s;
  s << std::setprecision(precision) << v;
  return s.str();
}
std::string optional(double v) { return v < 0.0 ? "-" : number(v); }

std::string label(const MethodOutcome& o) {
  if (o.method.rfind("dmvt", 0) == 0) return o.method + " step " + o.step + (o.step == "1" ? " (K)" : " (L)");
  return o.method + " " + o.step;
}

std::string genuine(const MethodOutcome& o) {
  if (o.verdict == Verdict::Infeasible) return "infeasible";
  if (o.verdict == Verdict::BeyondLimit) return "analytic-limit";
  if (o.verdict == Verdict::NumericalFailure || o.verdict == Verdict::NotProven) return "inconclusive";
  return "";
}

std::string csvField(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string markdownCell(std::string s) {
  for (std::size_t at = s.find('|'); at != std::string::npos; at = s.find('|', at + 2)) s.replace(at, 1, "\\|");
  return s;
}

void header(std::ostream& out, const SweepResult& r) {
  const SweepPoint& first = r.points.front();
  out << "sweep of " << r.parameter << " over " << r.points.size() << " values, spec " << r.specPath
      << (first.regional ? " (REGIONAL: bounds hold on the spec's box only)" : "") << "\n";
  out << "analytic limits of the classical baselines: observer sigma_min(A N_C) = " << number(first.limits.observer, 6)
      << ", controller sigma_min(A^T N_B) = " << number(first.limits.controller, 6) << "\n";
}

}  // namespace

void printTable(std::ostream& out, const SweepResult& r) {
  if (r.points.empty()) return;
  header(out, r);
  out << "C = exactly proven certificate; C* = proven exactly with a margin below verify_margin (valid for these\n"
         "exact gains, too thin to survive rounding them); D = proven that none exists (solver certificate or analytic limit);\n"
         "D? = no conclusion (numerical failure, or solved but not proven); - = not run; n/a = does not apply\n\n";
  out << std::left << std::setw(11) << r.parameter << std::setw(10) << "lipschitz" << std::setw(24) << "method"
      << std::setw(5) << "" << std::setw(11) << "margin" << std::setw(11) << "||K||" << std::setw(11) << "||L||"
      << std::setw(18) << "status" << std::setw(7) << "scaled" << "why\n";
  for (const SweepPoint& p : r.points)
    for (const MethodOutcome& o : p.outcomes)
      out << std::left << std::setw(11) << number(p.value, 6) << std::setw(10) << number(p.lipschitz, 6)
          << std::setw(24) << label(o) << std::setw(5) << verdictLetter(o.verdict) << std::setw(11) << optional(o.margin)
          << std::setw(11) << optional(o.normK) << std::setw(11) << optional(o.normL) << std::setw(18)
          << (o.status.empty() ? "-" : o.status) << std::setw(7) << (o.status.empty() ? "-" : o.scaled ? "yes" : "no")
          << (o.verdict == Verdict::Certified ? "" : o.reason) << "\n";
  out << "\n" << std::left << std::setw(24) << r.parameter;
  for (const SweepPoint& p : r.points) out << std::setw(10) << number(p.value, 6);
  out << "\n";
  for (std::size_t k = 0; k < r.points.front().outcomes.size(); ++k) {
    out << std::setw(24) << label(r.points.front().outcomes[k]);
    for (const SweepPoint& p : r.points) out << std::setw(10) << verdictLetter(p.outcomes[k].verdict);
    out << "\n";
  }
}

std::string toCsv(const SweepResult& r) {
  std::ostringstream s;
  s << "parameter,value,lipschitz,observer_limit,controller_limit,method,step,verdict,genuine_d,margin,norm_K,norm_L,"
       "status,scaled,seconds,reason\n";
  for (const SweepPoint& p : r.points)
    for (const MethodOutcome& o : p.outcomes)
      s << csvField(r.parameter) << ',' << number(p.value, 17) << ',' << number(p.lipschitz, 17) << ','
        << number(p.limits.observer, 17) << ',' << number(p.limits.controller, 17) << ',' << o.method << ',' << o.step
        << ',' << verdictLetter(o.verdict) << ',' << genuine(o) << ',' << (o.margin < 0 ? "" : number(o.margin, 6))
        << ',' << (o.normK < 0 ? "" : number(o.normK, 8)) << ',' << (o.normL < 0 ? "" : number(o.normL, 8)) << ','
        << o.status << ',' << (o.status.empty() ? "" : o.scaled ? "yes" : "no") << ',' << number(p.seconds, 4) << ','
        << csvField(o.reason) << '\n';
  return s.str();
}

std::string toMarkdown(const SweepResult& r) {
  std::ostringstream s;
  if (r.points.empty()) return "";
  header(s, r);
  s << "\n| method | ";
  for (const SweepPoint& p : r.points) s << r.parameter << " = " << number(p.value, 6) << " | ";
  s << "\n|---|";
  for (std::size_t i = 0; i < r.points.size(); ++i) s << "---|";
  s << "\n";
  for (std::size_t k = 0; k < r.points.front().outcomes.size(); ++k) {
    s << "| " << label(r.points.front().outcomes[k]) << " | ";
    for (const SweepPoint& p : r.points) s << verdictLetter(p.outcomes[k].verdict) << " | ";
    s << "\n";
  }
  s << "\nC: exactly proven certificate. C*: proven exactly, margin below verify_margin (too thin to round the gains). "
       "D: proven that none exists. D?: no conclusion.\n\n";
  s << "| " << r.parameter << " | method | verdict | margin | \\|\\|K\\|\\| | \\|\\|L\\|\\| | status | scaled | why |\n";
  s << "|---|---|---|---|---|---|---|---|---|\n";
  for (const SweepPoint& p : r.points)
    for (const MethodOutcome& o : p.outcomes)
      s << "| " << number(p.value, 6) << " | " << label(o) << " | " << verdictLetter(o.verdict) << " | "
        << optional(o.margin) << " | " << optional(o.normK) << " | " << optional(o.normL) << " | "
        << (o.status.empty() ? "-" : o.status) << " | " << (o.status.empty() ? "-" : o.scaled ? "yes" : "no") << " | "
        << markdownCell(o.verdict == Verdict::Certified ? "" : o.reason) << " |\n";
  return s.str();
}

}  // namespace obsctl::sweep
