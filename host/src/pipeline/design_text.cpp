#include "pipeline/design_text.hpp"

#include <iomanip>
#include <sstream>

namespace obsctl::pipeline {
namespace {
std::string number(double v) {
  std::ostringstream s;
  s << std::setprecision(3) << v;
  return s.str();
}
}  // namespace

std::string formatMatrix(const Eigen::MatrixXd& m, int precision) {
  std::ostringstream s;
  s << std::setprecision(precision);
  s << "[";
  for (Eigen::Index r = 0; r < m.rows(); ++r) {
    s << (r ? "; " : "");
    for (Eigen::Index c = 0; c < m.cols(); ++c) s << (c ? " " : "") << m(r, c);
  }
  s << "]";
  return s.str();
}

void printPolytope(std::ostream& out, const Polytope& poly) {
  out << "polytope: " << poly.fCoords.size() << " varying entr" << (poly.fCoords.size() == 1 ? "y" : "ies")
      << " in df/dx, " << poly.gCoords.size() << " in dg/dx"
      << (poly.regional ? "  (REGIONAL: bounds hold on the spec's box only; every claim below assumes the state stays in it)" : "  (global bounds)")
      << "\n";
  for (const auto* coords : {&poly.fCoords, &poly.gCoords})
    for (const auto& c : *coords)
      out << "  " << c.label() << " = " << c.derivative << " in [" << c.lo << ", " << c.hi << "]"
          << (c.userGiven ? " (user bound)" : "") << "\n";
  for (const auto& w : poly.warnings) out << "  warning: " << w << "\n";
}

void printCostWeight(std::ostream& out, const synth::CostWeight& cost) {
  if (cost.indefinite)
    out << "warning: the cost weight M = [[Q, S], [S^T, R]] is indefinite (smallest eigenvalue " << cost.minEigenvalue
        << "): it bounds nothing, so obsctl uses its PSD part M+ (J(M) <= J(M+) <= bound)\n";
}

void printStep(std::ostream& out, const std::string& name, const synth::StepOutcome& step) {
  out << name << ": " << solver::toString(step.solve.status) << " (" << step.solve.iterations << " iterations, "
      << std::setprecision(3) << step.solve.seconds * 1e3 << " ms" << (step.scaled ? ", scaled" : "") << ")"
      << std::setprecision(6);
  if (!step.ok()) out << ": " << step.solve.message;
  out << "\n";
}

void printCertificate(std::ostream& out, const verify::Certificate& cert, bool listVertices) {
  out << (cert.certified ? "CERTIFIED" : "NOT CERTIFIED") << ": " << cert.claim << "\n";
  if (listVertices)
    for (const auto& v : cert.vertices)
      out << "  vertex " << std::left << std::setw(28) << v.label << std::right << " largest eigenvalue "
          << std::setw(13) << v.largestEigenvalue << "  proven relative margin "
          << (v.margin >= 0 ? number(v.relativeMargin) : std::string("none")) << (v.ok() ? "" : "  FAIL") << "\n";
  else
    out << "  " << cert.vertices.size() << " vertices, smallest proven relative margin " << cert.minRelativeMargin
        << " (absolute " << cert.minMargin << ")\n";
  constexpr std::size_t kShown = 8;
  for (std::size_t i = 0; i < cert.failures.size() && i < kShown; ++i) out << "  failure: " << cert.failures[i] << "\n";
  if (cert.failures.size() > kShown) out << "  ... and " << cert.failures.size() - kShown << " more failures\n";
}

void printModes(std::ostream& out, const std::string& what, const std::vector<verify::VertexModes>& modes) {
  for (const auto& m : modes)
    out << "  " << what << " vertex " << std::left << std::setw(24) << m.label << std::right
        << " max Re(eigenvalue) " << std::setw(10) << m.spectralAbscissa << (m.spectralAbscissa >= 0 ? "  UNSTABLE" : "") << "\n";
}

}  // namespace obsctl::pipeline
