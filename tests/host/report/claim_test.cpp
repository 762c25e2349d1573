// A claim is printed only with its measured value: missing, NaN, infinite, empty values are
// refused, naming the claim, and nothing is rendered.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "report/claim.hpp"
#include "report/markdown.hpp"
#include "report/paper_claims.hpp"
#include "report/section.hpp"

namespace {

using namespace obsctl::report;

Claim claim(const std::string& id, Value v) { return measuredOnly(id, "a measured quantity", std::move(v)); }

TEST(Value, RefusesWhatWasNotMeasured) {
  EXPECT_FALSE(Value::number(std::nullopt).present());
  EXPECT_FALSE(Value::number(std::nan("")).present());
  EXPECT_FALSE(Value::number(std::numeric_limits<double>::infinity()).present());
  EXPECT_FALSE(Value::integer(std::nullopt).present());
  EXPECT_FALSE(Value::text("").present());
  EXPECT_FALSE(Value::matrix(Eigen::MatrixXd()).present());
  Eigen::MatrixXd m = Eigen::MatrixXd::Ones(2, 2);
  m(1, 0) = std::nan("");
  EXPECT_FALSE(Value::matrix(m).present());
  EXPECT_FALSE(Value::text("slope " + formatNumber(std::nan("")) + " at t = 2 s").present());
  EXPECT_FALSE(Value::text("||L|| = " + formatNumber(-std::numeric_limits<double>::infinity())).present());
  EXPECT_FALSE(Value::missing("solver failed").present());
  EXPECT_EQ(Value::missing("solver failed").problem(), "solver failed");
}

TEST(Value, RendersWhatWasMeasured) {
  EXPECT_EQ(Value::number(-0.19462, 4).rendered(), "-0.1946");
  EXPECT_EQ(Value::number(39.2345, 3, "1/s").rendered(), "39.2 1/s");
  EXPECT_EQ(Value::integer(8).rendered(), "8");
  EXPECT_EQ(Value::matrix((Eigen::MatrixXd(2, 2) << 1, -2.5, 0, 4).finished()).rendered(), "[1 -2.5; 0 4]");
  EXPECT_EQ(Value::text("a_o=-3.33 b=-2").rendered(), "a_o=-3.33 b=-2");
  EXPECT_EQ(formatNumber(-0.0), "0");
}

TEST(ClaimList, RefusesAClaimWithoutItsValueNamingIt) {
  ClaimList list;
  list.add(claim("audit.controller.abscissa", Value::number(-0.32)));
  list.add(claim("audit.observer.abscissa", Value::number(std::nan(""))));
  list.add(claim("design.K", Value::missing("synthesis failed")));
  try {
    list.requireComplete();
    FAIL() << "a claim without its value was accepted";
  } catch (const MissingMeasurement& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("audit.observer.abscissa"), std::string::npos) << what;
    EXPECT_NE(what.find("design.K"), std::string::npos) << what;
    EXPECT_NE(what.find("synthesis failed"), std::string::npos) << what;
    EXPECT_EQ(what.find("audit.controller.abscissa"), std::string::npos) << "a measured claim was named: " << what;
  }
  EXPECT_THROW(list.claims(), MissingMeasurement);
}

TEST(ClaimList, RefusesADuplicateId) {
  ClaimList list;
  list.add(claim("x", Value::number(1.0)));
  EXPECT_THROW(list.add(claim("x", Value::number(2.0))), std::logic_error);
}

TEST(Markdown, RendersNothingWhenAClaimLacksItsValue) {
  Section ok;
  ok.title = "complete";
  ok.claims.add(claim("a", Value::number(1.0)));
  Section bad;
  bad.title = "incomplete";
  bad.claims.add(claim("b.missing", Value::number(std::nullopt)));
  std::vector<Section> sections;
  sections.push_back(std::move(ok));
  sections.push_back(std::move(bad));
  try {
    (void)renderMarkdown(ReportHeader{}, sections);
    FAIL() << "rendered a report with a claim lacking its value";
  } catch (const MissingMeasurement& e) {
    EXPECT_NE(std::string(e.what()).find("b.missing"), std::string::npos) << e.what();
  }
}

TEST(Markdown, RefusesATableWithANonFiniteNumber) {
  Section s;
  s.title = "vertices";
  s.claims.add(claim("a", Value::number(1.0)));
  s.body = "| vertex | max Re |\n|---|---|\n| b=-2 | " + formatNumber(std::nan("")) + " |\n";
  std::vector<Section> sections;
  sections.push_back(std::move(s));
  EXPECT_THROW((void)renderMarkdown(ReportHeader{}, sections), MissingMeasurement);
}

TEST(Markdown, QuotesThePaperOnceAndPrintsTheMeasurement) {
  Section s;
  s.title = "audit";
  const Quote q{"Section IV", "we obtain K"};
  s.claims.add(quoted("k1", "first", q, Value::number(2.5), Agreement::Holds));
  s.claims.add(quoted("k2", "second", q, Value::number(-1.0), Agreement::Fails));
  std::vector<Section> sections;
  sections.push_back(std::move(s));
  ReportHeader h;
  h.title = "t";
  h.command = "obsctl report -o docs";
  h.inputsSha256 = "abc";
  const std::string md = renderMarkdown(h, sections);
  EXPECT_NE(md.find("| `k1` | first | [P1] (Section IV) | 2.5 | holds |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `k2` | second | [P1] (Section IV) | -1 | does NOT hold |"), std::string::npos) << md;
  const std::size_t quote = md.find("*\"we obtain K\"*");
  ASSERT_NE(quote, std::string::npos) << md;
  EXPECT_EQ(md.find("*\"we obtain K\"*", quote + 1), std::string::npos) << "the quotation is printed twice";
  EXPECT_NE(md.find("Generated, do not edit"), std::string::npos);
  EXPECT_NE(md.find("`obsctl report -o docs`"), std::string::npos);
}

TEST(Markdown, EscapesTableCells) { EXPECT_EQ(tableCell("||K|| = 1\nnext"), "\\|\\|K\\|\\| = 1 next"); }

}  // namespace
