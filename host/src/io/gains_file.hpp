// gains.json: the certified design (written by synth) or gains to audit (read by verify).
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>

#include "pipeline/design_run.hpp"
#include "sampled/verdict.hpp"

namespace obsctl::io {

struct Gains {
  Eigen::MatrixXd K, L;
  std::optional<Eigen::MatrixXd> Pc, P0;  // present when the file carries a certificate
  std::string source;
  std::string relaxation;  // "vertices", "d-scaling", or empty when the file does not say
  // The D-scaled relaxation's multiplier for Pc and P0 (a_c, a_o, then b entries), if any.
  std::optional<Eigen::VectorXd> multiplier;
};

// Throws InputError naming the file and field.
Gains readGains(const std::string& path, int n, int m, int p);
// The same on the file's text, which `path` names in messages.
Gains parseGains(const std::string& text, const std::string& path, int n, int m, int p);

// With sampled, the sampled-data verdict as "sampled" (the firmware build reads
// "sampled"."firmware_rate_certified" and the certified range from it). extraSections: a
// JSON object (text) whose members are added to the document (the loop's bounds,
// bounds/bounds_text.hpp); empty for none.
std::string gainsJson(const Spec& spec, const pipeline::DesignRun& run, const sampled::SampledVerdict* sampled = nullptr,
                      const std::string& extraSections = {});

}  // namespace obsctl::io
