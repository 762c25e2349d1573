#include "report/section.hpp"

#include "report/paper_claims.hpp"

namespace obsctl::report {

Claim quoted(std::string id, std::string what, const Quote& quote, Value measured, Agreement agreement) {
  return Claim{std::move(id), std::move(what), quote.text, quote.where, std::move(measured), agreement};
}

Claim measuredOnly(std::string id, std::string what, Value measured) {
  return Claim{std::move(id), std::move(what), "", "", std::move(measured), Agreement::NotComparable};
}

}  // namespace obsctl::report
