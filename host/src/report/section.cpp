#include "report/section.hpp"

#include "report/paper_claims.hpp"

namespace obsctl::report {

Claim quoted(std::string id, std::string what, const Quote& quote, Value measured, Agreement agreement) {
  return Claim{std::move(id), std::move(what), quote.text, quote.where, "", std::move(measured), agreement};
}

Claim quotedValue(std::string id, std::string what, const Quote& quote, std::string paperValue, Value measured,
                  Agreement agreement) {
  Claim c = quoted(std::move(id), std::move(what), quote, std::move(measured), agreement);
  c.paperValue = std::move(paperValue);
  return c;
}

Claim measuredOnly(std::string id, std::string what, Value measured) {
  return Claim{std::move(id), std::move(what), "", "", "", std::move(measured), Agreement::NotComparable};
}

}  // namespace obsctl::report
