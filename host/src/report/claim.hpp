// The report is a list of claims: what the paper states (quoted, with where it says it)
// beside what obsctl measured. A claim without its measurement (missing, NaN, empty) is
// refused before anything is written, so the report can never print a blank beside a
// quotation.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace obsctl::report {

// A measured value, rendered once. Numbers and matrices must be finite; text non-empty.
class Value {
 public:
  static Value number(std::optional<double> v, int significant = 4, std::string unit = "");
  static Value integer(std::optional<long long> v);
  static Value matrix(const Eigen::MatrixXd& m, int significant = 4);
  // A verdict, a vertex label, numbers composed with formatNumber: produced by code, not
  // typed. Refused when empty or when a composed number was not finite.
  static Value text(std::string s);
  static Value missing(std::string why);

  bool present() const { return problem_.empty(); }
  const std::string& problem() const { return problem_; }  // why it is not present
  const std::string& rendered() const { return rendered_; }

 private:
  std::string rendered_, problem_;
};

// Whether the measurement agrees with the paper; computed, never typed.
enum class Agreement { Holds, Fails, NotComparable };

struct Claim {
  std::string id;        // stable name, e.g. "audit.observer.worst_vertex"
  std::string what;      // what is compared, one line, no numbers
  std::string paper;     // the paper's statement (a quotation from specs/paper_claims.toml) or empty
  std::string where;     // where the paper says it ("Section IV"), empty with paper
  std::string paperValue;  // the paper's own value in that quotation (a Table I letter), or empty
  Value measured;        // what obsctl computed
  Agreement agreement = Agreement::NotComparable;
};

// Thrown when a claim has no measured value; names every such claim.
class MissingMeasurement : public std::runtime_error {
 public:
  explicit MissingMeasurement(const std::vector<std::string>& lines);
};

class ClaimList {
 public:
  // Keeps every claim, so that one run names all the missing ones; a duplicate id is a bug.
  void add(Claim claim);
  // Throws MissingMeasurement naming every claim without its value.
  void requireComplete() const;
  // The claims, only when complete (requireComplete): what gets rendered.
  const std::vector<Claim>& claims() const;
  const Claim& get(const std::string& id) const;  // throws std::out_of_range

 private:
  std::vector<Claim> claims_;
};

std::string agreementText(Agreement a);  // "holds", "does NOT hold", "-"

// Significant-digit formatting shared by every number in the report. A non-finite value
// renders as notFiniteMark, which Value::text and the markdown renderer refuse: a number
// composed into a text cannot slip through as "nan".
std::string formatNumber(double v, int significant = 4);
extern const char* const notFiniteMark;
bool hasNotFinite(const std::string& text);

}  // namespace obsctl::report
