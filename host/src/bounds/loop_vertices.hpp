// The closed loop z = (x, e), e = x - xhat, at every vertex of its polytope, with the
// paper's noise as more coordinates (docs/method.md, "Sampled-data certificate"): the
// scenarios multiply y by 1 + sigma and, where they say so, f by the same 1 + sigma, with
// |sigma| <= amplitude. With f(x) = Jf(a_c) x and g(x) = G(b'') x (mean values between x
// and 0; g(0) = 0 needed), e' picks up sigma (Jf(a_c) - L G(b'')) x and the plant's Jf(a_c)
// becomes (1 + sigma) Jf(a_c). The matrix is affine in each coordinate separately, so
// an LMI affine in it holds on the whole box when it holds at every vertex.
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "polytope/polytope.hpp"
#include "spec/spec.hpp"
#include "verify/exact.hpp"

namespace obsctl::bounds {

struct Noise {
  double amplitudeY = 0.0;  // y times 1 + sigma, |sigma| <= amplitudeY
  bool onF = false;         // f times the same 1 + sigma
};

struct LoopVertex {
  verify::RationalMatrix phi;  // z' = phi z (continuous), 2n x 2n
  std::string label;
};

// Why the noise of a spec is outside this model (g(0) != 0, g depends on u), empty when
// it is inside.
std::string noiseNotCovered(const Spec& spec);

// Why these bounds are not computed for a design, empty when they are: they enumerate the
// vertices (several solves over 4^q 2^r blocks, more with noise), so where the design itself
// left the vertices for the D-scaled LMI because they cost too much, so would they.
std::string verticesNotCovered(const Spec& spec, const Polytope& poly);

// Phi at every vertex (a_c, a_o, b, and with noise b'' and sigma = +-amplitude).
std::vector<LoopVertex> loopVertices(const Spec& spec, const Polytope& poly, const Eigen::MatrixXd& K,
                                     const Eigen::MatrixXd& L, const Noise& noise);

// I + h Phi of each vertex, h = 1 / rate_hz exactly: the Euler loop's step matrices.
std::vector<verify::RationalMatrix> eulerSteps(const std::vector<LoopVertex>& vertices, double rateHz);

}  // namespace obsctl::bounds
