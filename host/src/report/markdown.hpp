// The report as markdown: banner (command, input hash), then each section's prose, its
// claims table (paper quoted | obsctl measured | holds?) and its generated body.
#pragma once

#include <string>
#include <vector>

#include "report/section.hpp"

namespace obsctl::report {

struct ReportHeader {
  std::string title;
  std::string command;      // the exact command that regenerates the file
  std::string inputsSha256; // of every input file and option
  std::vector<std::string> inputs;  // what the hash covers, one line each
  std::string source;       // the paper's citation
  std::string claimsPath;   // where the quotations come from
};

// Throws MissingMeasurement (naming every claim without its value) before rendering anything.
std::string renderMarkdown(const ReportHeader& header, const std::vector<Section>& sections);

// Escapes what would break a markdown table cell.
std::string tableCell(const std::string& text);

}  // namespace obsctl::report
