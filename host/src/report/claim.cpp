#include "report/claim.hpp"

#include <cmath>
#include <cstdio>
#include <sstream>

namespace obsctl::report {

const char* const notFiniteMark = "<not finite>";

bool hasNotFinite(const std::string& text) { return text.find(notFiniteMark) != std::string::npos; }

std::string formatNumber(double v, int significant) {
  if (!std::isfinite(v)) return notFiniteMark;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", significant, v);
  std::string s(buf);
  // -0 and 0 print alike: a sign on zero is noise of the arithmetic, not a finding.
  if (s == "-0") s = "0";
  return s;
}

Value Value::number(std::optional<double> v, int significant, std::string unit) {
  if (!v) return missing("no value");
  if (!std::isfinite(*v)) return missing("not finite (" + std::to_string(*v) + ")");
  Value out;
  out.rendered_ = formatNumber(*v, significant) + (unit.empty() ? "" : " " + unit);
  return out;
}

Value Value::integer(std::optional<long long> v) {
  if (!v) return missing("no value");
  Value out;
  out.rendered_ = std::to_string(*v);
  return out;
}

Value Value::matrix(const Eigen::MatrixXd& m, int significant) {
  if (m.size() == 0) return missing("empty matrix");
  if (!m.allFinite()) return missing("matrix with a non-finite entry");
  std::ostringstream s;
  s << "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    s << (r ? "; " : "");
    for (Eigen::Index c = 0; c < m.cols(); ++c) s << (c ? " " : "") << formatNumber(m(r, c), significant);
  }
  s << "]";
  Value out;
  out.rendered_ = s.str();
  return out;
}

Value Value::text(std::string s) {
  if (s.empty()) return missing("empty text");
  if (hasNotFinite(s)) return missing("a number in it is not finite: " + s);
  Value out;
  out.rendered_ = std::move(s);
  return out;
}

Value Value::missing(std::string why) {
  Value out;
  out.problem_ = why.empty() ? "missing" : std::move(why);
  return out;
}

namespace {
std::string joinLines(const std::vector<std::string>& lines) {
  std::string out = "claims without their measured value:";
  for (const std::string& l : lines) out += "\n  " + l;
  return out;
}
}  // namespace

MissingMeasurement::MissingMeasurement(const std::vector<std::string>& lines) : std::runtime_error(joinLines(lines)) {}

void ClaimList::add(Claim claim) {
  if (claim.id.empty()) throw std::logic_error("report: a claim without an id: " + claim.what);
  for (const Claim& c : claims_)
    if (c.id == claim.id) throw std::logic_error("report: claim " + claim.id + " added twice");
  claims_.push_back(std::move(claim));
}

void ClaimList::requireComplete() const {
  std::vector<std::string> missing;
  for (const Claim& c : claims_)
    if (!c.measured.present()) missing.push_back(c.id + " (" + c.what + "): " + c.measured.problem());
  if (!missing.empty()) throw MissingMeasurement(missing);
}

const std::vector<Claim>& ClaimList::claims() const {
  requireComplete();
  return claims_;
}

const Claim& ClaimList::get(const std::string& id) const {
  for (const Claim& c : claims_)
    if (c.id == id) return c;
  throw std::out_of_range("report: no claim " + id);
}

std::string agreementText(Agreement a) {
  switch (a) {
    case Agreement::Holds: return "holds";
    case Agreement::Fails: return "does NOT hold";
    case Agreement::NotComparable: return "-";
  }
  return "-";
}

}  // namespace obsctl::report
