// The audit of gains from any source against a spec (obsctl verify, the main job's audit of
// the published gains). With Pc and P0 in the file the closed-loop certificate is checked
// directly; otherwise each part is searched for and then proven exactly. An unstable
// vertex is the reason no certificate can exist. Nothing here prints: audit/audit_text
// says what was found.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "io/gains_file.hpp"
#include "polytope/polytope.hpp"
#include "sampled/verdict.hpp"
#include "solver/sdp.hpp"
#include "spec/spec.hpp"
#include "synth/synthesis.hpp"
#include "verify/certificate.hpp"

namespace obsctl::audit {

// The controller (u = -K x) or the observer (e' = (A - L G) e) on its own.
struct PartAudit {
  std::vector<verify::VertexModes> modes;
  std::string notFound;                  // the solver's message when no Lyapunov matrix was found
  std::optional<verify::Certificate> cert;
  bool unstable() const;                 // a vertex with an eigenvalue at or right of 0
  bool certified() const { return cert && cert->certified; }
};

// How the closed loop was checked.
enum class ClosedLoopRoute {
  RelaxedFileMultiplier,    // the file's Pc, P0 and D-scaled relaxation multiplier
  RelaxedSearchedMultiplier,  // the file's Pc and P0, a multiplier searched for
  FileLyapunov,             // the file's Pc and P0 at every vertex
  Searched,                 // Pc and P0 searched for, both parts being certified
  NotAttempted,             // a part is not certified
};

struct ClosedLoopAudit {
  ClosedLoopRoute route = ClosedLoopRoute::NotAttempted;
  std::string notFound;  // no multiplier, or the solver's message when no Pc, P0 was found
  std::optional<verify::Certificate> cert;
  bool certified() const { return cert && cert->certified; }
};

struct GainsAudit {
  synth::CostWeight weight;
  // A design on the D-scaled relaxation with its Pc and P0: the parts are not checked
  // separately (2^q and 2^q 2^r vertices, which is what the relaxation exists to avoid).
  bool partsSkipped = false;
  PartAudit controller, observer;
  ClosedLoopAudit closedLoop;
  sampled::SampledVerdict sampled;     // the loop the firmware would run, at the spec's rate
  std::vector<std::string> overBound;  // gains over the spec's K_max, L_max
  bool passed() const { return closedLoop.certified() && overBound.empty(); }
};

GainsAudit auditGains(const Spec& spec, const Polytope& poly, const io::Gains& gains, const solver::SdpSolver& solver,
                      const solver::SdpOptions& options);

}  // namespace obsctl::audit
