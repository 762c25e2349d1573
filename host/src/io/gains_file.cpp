#include "io/gains_file.hpp"

#include <nlohmann/json.hpp>

#include <cmath>

#include "io/json_text.hpp"
#include "spec/input_error.hpp"
#include "spec/input_file.hpp"
#include "spec/limits.hpp"
#include "util/atomic_file.hpp"

#ifndef OBSCTL_VERSION
#define OBSCTL_VERSION "unknown"
#endif

namespace obsctl::io {
namespace {

using nlohmann::json;

Eigen::MatrixXd readMatrix(const json& doc, const std::string& path, const std::string& key, int rows, int cols) {
  if (!doc.contains(key)) throw InputError(path, key, "missing");
  const json& v = doc.at(key);
  if (!v.is_array() || static_cast<int>(v.size()) != rows)
    throw InputError(path, key, "must be an array of " + std::to_string(rows) + " rows");
  Eigen::MatrixXd out(rows, cols);
  for (int r = 0; r < rows; ++r) {
    const json& row = v[static_cast<std::size_t>(r)];
    const std::string field = key + "[" + std::to_string(r + 1) + "]";
    if (!row.is_array() || static_cast<int>(row.size()) != cols)
      throw InputError(path, field, "must have " + std::to_string(cols) + " entries");
    for (int c = 0; c < cols; ++c) {
      const json& e = row[static_cast<std::size_t>(c)];
      if (!e.is_number()) throw InputError(path, field + "[" + std::to_string(c + 1) + "]", "must be a number");
      out(r, c) = e.get<double>();
      if (!std::isfinite(out(r, c))) throw InputError(path, field + "[" + std::to_string(c + 1) + "]", "must be finite");
      // The same bound as a spec's numbers: products of gains and model stay finite.
      if (std::fabs(out(r, c)) > limits::kMaxMagnitude)
        throw InputError(path, field + "[" + std::to_string(c + 1) + "]",
                         "magnitude above the limit " + std::to_string(static_cast<long long>(limits::kMaxMagnitude)));
    }
  }
  return out;
}

// A list of finite numbers of any length (the multiplier: its size is the proof's to check).
Eigen::VectorXd readVector(const json& doc, const std::string& path, const std::string& key) {
  const json& v = doc.at(key);
  if (!v.is_array() || v.size() > static_cast<std::size_t>(limits::kMaxSpecBytes))
    throw InputError(path, key, "must be an array of numbers");
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (std::size_t k = 0; k < v.size(); ++k) {
    const std::string field = key + "[" + std::to_string(k + 1) + "]";
    if (!v[k].is_number()) throw InputError(path, field, "must be a number");
    out(static_cast<Eigen::Index>(k)) = v[k].get<double>();
    if (!std::isfinite(out(static_cast<Eigen::Index>(k)))) throw InputError(path, field, "must be finite");
    if (std::fabs(out(static_cast<Eigen::Index>(k))) > limits::kMaxMagnitude)
      throw InputError(path, field, "magnitude above the limit " + std::to_string(static_cast<long long>(limits::kMaxMagnitude)));
  }
  return out;
}

json vertices(const verify::Certificate& cert) {
  json out = json::array();
  for (const auto& v : cert.vertices) {
    json params = json::object();
    for (const auto& [name, value] : v.parameters) params[name] = value;
    out.push_back({{"label", v.label},
                   {"parameters", params},
                   {"largest_eigenvalue", v.largestEigenvalue},
                   {"margin", v.margin},
                   {"relative_margin", v.relativeMargin},
                   {"ok", v.ok()}});
  }
  return out;
}

// No wall-clock time: gains.json is a generated file, the same bytes for the same inputs
// (obsctl report hashes the firmware's); synth prints the solve times instead.
json solverJson(const std::string& name, const synth::StepOutcome& step) {
  return {{"name", name},
          {"status", solver::toString(step.solve.status)},
          {"code", step.solve.solverCode},
          {"iterations", step.solve.iterations},
          {"scaled", step.scaled},
          {"message", step.solve.message}};
}

json coordinates(const std::vector<PolytopeCoordinate>& coords) {
  json out = json::array();
  for (const auto& c : coords)
    out.push_back({{"entry", c.label()}, {"derivative", c.derivative}, {"lo", c.lo}, {"hi", c.hi}, {"user_given", c.userGiven}});
  return out;
}

json rateVerdictJson(const sampled::RateVerdict& r) {
  json out = {{"certified", r.certified}, {"solver_status", solver::toString(r.search.solve.status)}};
  if (r.search.solved()) {
    out["min_margin"] = r.cert.check.minRelativeMargin;
    out["rho_max"] = r.cert.rhoMax;
    out["rho"] = r.cert.rho;
    out["cost_bound"] = r.cert.costBound;
    out["P"] = matrixRows(r.cert.P);
    out["failures"] = r.cert.check.failures;
  }
  if (r.multiplier.size() > 0) out["multiplier"] = std::vector<double>(r.multiplier.data(), r.multiplier.data() + r.multiplier.size());
  return out;
}

json sampledJson(const sampled::SampledVerdict& v) {
  json out;
  out["claim"] = "P > 0 and [[P - h T^T M+ T, Ad^T P], [P Ad, P]] > 0 at every vertex of the Euler loop z+ = Ad z, z = (x, e), exact";
  out["rate_hz"] = v.rateHz;
  out["covered"] = v.covered;
  // "d-scaling": one LMI and the lemma of docs/relaxation.md prove the claim on the whole box.
  out["relaxation"] = v.relaxation;
  if (!v.covered) {
    out["not_covered"] = v.notCovered;
    out["firmware_rate_certified"] = false;
    return out;
  }
  out["firmware_rate_certified"] = v.certifiedAtRate();
  out["solve"] = rateVerdictJson(v.solve);
  if (v.headerChecked) {
    out["header"] = rateVerdictJson(v.header);
    out["header"]["differences"] = v.headerDifferences;
    out["header"]["approximations"] = v.headerApproximations;
  }
  out["not_covered"] = v.arithmeticNote;
  const sampled::RateRange& r = v.range;
  // highest_hz null: every rate above lowest_hz is certified (monotone in the step).
  out["certified_rates"] = {{"found", r.found},
                            {"lowest_hz", r.found ? json(r.lowestHz) : json(nullptr)},
                            {"highest_hz", nullptr},
                            {"refused_hz", r.refusedHz},
                            {"refusal_proven", r.refusalProven},
                            {"refusal", r.refusalReason},
                            {"solves", r.solves},
                            {"searched", r.searched}};
  return out;
}

}  // namespace

Gains readGains(const std::string& path, int n, int m, int p) {
  return parseGains(readInputFile(path, "gains file"), path, n, m, p);
}

Gains parseGains(const std::string& text, const std::string& path, int n, int m, int p) {
  const json doc = parseJsonText(text, path);
  if (!doc.is_object()) throw InputError(path, "", "must be a JSON object");
  Gains g;
  g.K = readMatrix(doc, path, "K", m, n);
  g.L = readMatrix(doc, path, "L", n, p);
  if (doc.contains("Pc") || doc.contains("P0")) {
    g.Pc = readMatrix(doc, path, "Pc", n, n);
    g.P0 = readMatrix(doc, path, "P0", n, n);
    if (*g.Pc != g.Pc->transpose()) throw InputError(path, "Pc", "must be symmetric");
    if (*g.P0 != g.P0->transpose()) throw InputError(path, "P0", "must be symmetric");
  }
  if (doc.contains("source") && doc["source"].is_string()) g.source = doc["source"].get<std::string>();
  if (doc.contains("relaxation")) {
    if (!doc["relaxation"].is_string()) throw InputError(path, "relaxation", "must be a string");
    g.relaxation = doc["relaxation"].get<std::string>();
    if (g.relaxation != "vertices" && g.relaxation != "d-scaling")
      throw InputError(path, "relaxation", "must be \"vertices\" or \"d-scaling\", not \"" + g.relaxation + "\"");
  }
  if (doc.contains("multiplier")) {
    if (!g.Pc) throw InputError(path, "multiplier", "given without Pc and P0, whose certificate it belongs to");
    g.multiplier = readVector(doc, path, "multiplier");
  }
  return g;
}

std::string gainsJson(const Spec& spec, const pipeline::DesignRun& run, const sampled::SampledVerdict* sampled,
                      const std::string& extraSections) {
  const synth::Synthesis& d = run.design;
  const verify::Certificate& augmented = run.augmented;
  const verify::Certificate& controller = run.controller;
  json doc;
  doc["version"] = OBSCTL_VERSION;
  doc["spec"] = spec.name;
  doc["spec_sha256"] = spec.sha256;
  doc["certified"] = augmented.certified;
  doc["regional"] = d.poly.regional;
  doc["K"] = matrixRows(d.K);
  doc["L"] = matrixRows(d.L);
  // Pc and P0 are the continuous certificate's: left out when it does not hold (a design
  // for the sampled loop whose gains the continuous check refuses), so that verify does
  // not read them as one.
  if (augmented.certified) {
    doc["Pc"] = matrixRows(d.Pc);
    doc["P0"] = matrixRows(d.P0);
    // The D-scaled relaxation's certificate is (Pc, P0, multiplier): verify proves it at
    // the relaxation's cost instead of at every vertex.
    if (run.relaxation == "d-scaling")
      doc["multiplier"] = std::vector<double>(run.multiplierAugmented.data(), run.multiplierAugmented.data() + run.multiplierAugmented.size());
  }
  doc["relaxation"] = run.relaxation;
  doc["design_loop"] = spec.design.loop;
  doc["norm_K"] = d.K.operatorNorm();
  doc["norm_L"] = d.L.operatorNorm();
  doc["cost_bound"] = d.costBound;
  doc["min_margin"] = augmented.minRelativeMargin;
  doc["min_margin_absolute"] = augmented.minMargin;
  doc["verify_margin"] = spec.design.verifyMargin;
  doc["strictness"] = run.strictnessUsed;
  doc["notes"] = run.notes;
  // What "certified" relies on without proof: a user Jacobian bound narrower than the
  // proven enclosure, which sampling did not refute.
  doc["caveats"] = d.poly.warnings;
  doc["cost_weight"] = {{"indefinite", d.cost.indefinite}, {"min_eigenvalue", d.cost.minEigenvalue}, {"M_plus", matrixRows(d.cost.Mplus)}};
  doc["polytope"] = {{"f", coordinates(d.poly.fCoords)}, {"g", coordinates(d.poly.gCoords)}, {"A_folded", matrixRows(d.poly.A)}, {"C_folded", matrixRows(d.poly.C)}};
  doc["scaling"] = {{"applied", d.scaled}, {"reason", d.scalingReason}, {"d", std::vector<double>(d.scaling.d.data(), d.scaling.d.data() + d.scaling.d.size())}, {"tau", d.scaling.tau}};
  doc["solver"] = {solverJson("csdp", d.step1), solverJson("csdp", d.step2)};
  doc["solver"][0]["step"] = "controller";
  doc["solver"][1]["step"] = "observer";
  doc["vertices"] = vertices(augmented);
  doc["controller_certificate"] = {{"certified", controller.certified}, {"min_margin", controller.minRelativeMargin}, {"vertices", vertices(controller)}};
  if (sampled != nullptr) doc["sampled"] = sampledJson(*sampled);
  if (!extraSections.empty()) {
    const json extra = json::parse(extraSections);
    for (const auto& [key, value] : extra.items()) doc[key] = value;
  }
  return doc.dump(2) + "\n";
}

}  // namespace obsctl::io
