// specs/paper_claims.toml: the quotations the report sets beside its measurements. The
// paper's Table I and figures read as the paper states them; a malformed file is refused
// naming the field.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "report/paper_claims.hpp"
#include "spec/input_error.hpp"
#include "util/atomic_file.hpp"

namespace {

using namespace obsctl::report;
namespace fs = std::filesystem;

const std::string claimsPath = OBSCTL_SOURCE_DIR "/specs/paper_claims.toml";

TEST(PaperClaims, ReadsTheRepositorysFile) {
  const PaperClaims c = loadPaperClaims(claimsPath);
  EXPECT_EQ(c.table1Gamma, (std::vector<double>{33.3, 333, 3330, 33300, 333300}));
  EXPECT_EQ(c.table1Proposed, (std::vector<std::string>{"C", "C", "C", "C", "C"}));
  EXPECT_EQ(c.table1Method13, (std::vector<std::string>{"C", "C", "C", "D", "D"}));
  ASSERT_EQ(c.figures.size(), 3u);
  EXPECT_EQ(c.figures[0].scenario, "sine140");
  EXPECT_EQ(c.figures[0].state, 1);
  EXPECT_EQ(c.figures[1].state, 3);
  EXPECT_EQ(c.figures[2].state, 2);
  EXPECT_DOUBLE_EQ(c.figures[2].f1, 3800.0);
  EXPECT_DOUBLE_EQ(c.gamma, 3.33);
  EXPECT_TRUE(fs::exists(c.gainsPath)) << c.gainsPath;
  EXPECT_FALSE(c.theorem1.text.empty());
  EXPECT_FALSE(c.theorem1.where.empty());
}

// The repository's file with one edit, written beside the build.
std::string edited(const std::string& from, const std::string& to) {
  std::string text = obsctl::readFile(claimsPath);
  const std::size_t at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  text.replace(at, from.size(), to);
  const std::string path = OBSCTL_BINARY_DIR "/report_test_claims.toml";
  obsctl::writeFileAtomically(path, text);
  return path;
}

void expectRefused(const std::string& path, const std::string& field) {
  try {
    (void)loadPaperClaims(path);
    FAIL() << "accepted a file with a bad " << field;
  } catch (const obsctl::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(PaperClaims, RefusesALetterTableIDoesNotUse) {
  expectRefused(edited("method13 = [\"C\", \"C\", \"C\", \"D\", \"D\"]", "method13 = [\"C\", \"C\", \"C\", \"D\", \"X\"]"),
                "table1.method13[5]");
}

TEST(PaperClaims, RefusesAnUnknownKey) { expectRefused(edited("[theorem1]\n", "[theorem1]\npage = 3\n"), "theorem1.page"); }

TEST(PaperClaims, RefusesAQuotationWithoutItsPlace) {
  expectRefused(edited("where = \"Section III.B, (26)\"\n", ""), "schur26.where");
}

TEST(PaperClaims, RefusesTableILettersThatDoNotMatchItsColumns) {
  expectRefused(edited("proposed = [\"C\", \"C\", \"C\", \"C\", \"C\"]", "proposed = [\"C\", \"C\"]"), "table1");
}

}  // namespace
