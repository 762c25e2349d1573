// `obsctl campaign --merge`: every run's record into one summary. The summary is a
// function of the records alone, read in run order, so it is byte for byte the same
// however the runs were split between processes and machines.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "campaign/campaign_file.hpp"
#include "campaign/certificate.hpp"
#include "campaign/record.hpp"

namespace obsctl::campaign {

struct MergeOutput {
  std::string markdown;  // summary.md
  std::string csv;       // results.csv: every record's row, in run order
  // Plot data and gnuplot scripts: {file name, content}; each script draws name.png.
  std::vector<std::pair<std::string, std::string>> plotFiles;
  std::vector<std::string> plots;  // the scripts' base names
  long runs = 0, converged = 0;
};

// Throws InputError naming the results folder when records are missing. replayCampaign is
// the campaign file as the replay commands should name it; terminal gnuplot's. cert: what
// the design's certificate covers, each run set beside it; onF: per scenario name, whether
// its noise is on f too.
MergeOutput mergeRecords(const Campaign& c, const std::vector<Record>& records, const std::string& replayCampaign,
                         const std::string& terminal, const Certificate& cert, const std::map<std::string, bool>& onF);

}  // namespace obsctl::campaign
