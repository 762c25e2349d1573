#include <iostream>

#include "cli/commands.hpp"
#include "cli/exit_codes.hpp"

namespace obsctl::cli {

int runSynth(const std::string& specPath, const std::string& outDir, const CommonOptions& common,
             synth_run::SynthResult* result, const std::vector<std::string>& sets) {
  synth_run::SynthRequest request{specPath, outDir, {}, common.verbose};
  for (const std::string& s : sets) request.edits.push_back(parseSpecEdit(s));
  const synth_run::SynthResult r = synth_run::synthesize(request, std::cout);
  if (result != nullptr) *result = r;
  if (r.status == synth_run::SynthStatus::written) return exit_code::ok;
  std::cerr << "obsctl synth: " << r.refusal << "\n";
  return r.status == synth_run::SynthStatus::notCertified ? exit_code::notCertified : exit_code::internal;
}

}  // namespace obsctl::cli
