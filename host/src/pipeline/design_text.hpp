// A design's parts as synth and verify print them: short, and every number is one obsctl
// computed.
#pragma once

#include <Eigen/Dense>
#include <ostream>
#include <string>

#include "polytope/polytope.hpp"
#include "synth/synthesis.hpp"
#include "verify/certificate.hpp"

namespace obsctl::pipeline {

std::string formatMatrix(const Eigen::MatrixXd& m, int precision = 6);
void printPolytope(std::ostream& out, const Polytope& poly);
void printCostWeight(std::ostream& out, const synth::CostWeight& cost);
void printStep(std::ostream& out, const std::string& name, const synth::StepOutcome& step);
void printCertificate(std::ostream& out, const verify::Certificate& cert, bool listVertices);
void printModes(std::ostream& out, const std::string& what, const std::vector<verify::VertexModes>& modes);

}  // namespace obsctl::pipeline
