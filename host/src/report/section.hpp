// One section of the report: prose without numbers, the claims (paper beside obsctl), and
// generated markdown after them (tables, figures) whose every number obsctl computed.
#pragma once

#include <string>
#include <vector>

#include "report/claim.hpp"

namespace obsctl::report {

struct Section {
  std::string title;
  std::string intro;  // fixed prose: no numbers (they belong in claims)
  ClaimList claims;
  std::string body;   // generated markdown after the claims table
};

// A claim quoting the paper (quote.text, quote.where).
struct Quote;
Claim quoted(std::string id, std::string what, const Quote& quote, Value measured,
             Agreement agreement = Agreement::NotComparable);
// The same, with the paper's own value in that quotation (one cell of a table) shown.
Claim quotedValue(std::string id, std::string what, const Quote& quote, std::string paperValue, Value measured,
                  Agreement agreement = Agreement::NotComparable);
// A claim the paper does not make (nothing to quote): what obsctl measures alone.
Claim measuredOnly(std::string id, std::string what, Value measured);

// Holds when the measured condition is true, Fails otherwise.
inline Agreement holdsIf(bool condition) { return condition ? Agreement::Holds : Agreement::Fails; }

}  // namespace obsctl::report
