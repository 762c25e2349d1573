// The sampled-data certificate on the D-scaled relaxation (docs/sampled-data.md, "Many
// varying entries"): the same claim as certifyDiscrete, proven at a cost polynomial in the
// number of varying entries instead of one Schur block per vertex (4^q 2^r of them).
//
// With Phi = (Ad - I) / h, the Euler loop's step at a point of the box is
//   Phi(delta) = Phi0 + sum_k delta_k u_k v_k^T,   |delta_k| <= 1,
// (a_c: e_row, radius e_col^T in the x part; a_o: the same in the e part; b: the column
// -L e_row of the e part, radius e_col^T), and
//   T(delta) = [[-He(P Phi) - Qt, Phi^T P], [P Phi, P / h]] > 0,   Qt = W / h,
// is affine in delta and, by its Schur complement (P / h > 0), is
//   D(delta) = He(P Phi) + Qt + h Phi^T P Phi = (Ad^T P Ad - P + W) / h < 0,
// certifyDiscrete's decrease block. -T(delta) = N + He(U diag(delta) V) with N = -T(0),
// U's columns [P u_k; -P u_k] and V's rows [v_k^T, 0], so the lemma of the continuous
// relaxation (docs/relaxation.md) applies unchanged: for a diagonal D > 0,
//   R = [[N + V^T D V, U], [U^T, -D]] < 0   implies   -T(delta) < 0 on the whole box.
// What is proven, exactly (dyadic arithmetic, relax/pd_proof.hpp), in the original
// coordinates: P > 0, every D_k > 0, and R + m diag(I_2n, 0) < 0, so D(delta) <= -m I for
// every delta; m >= verify_margin * size, size >= ||D(delta)||_F for every delta (a bound
// that grows with h), the test certifyDiscrete applies vertex by vertex, only stricter.
// One LMI of size 4n + 2q + r replaces the 4^q 2^r blocks of size 4n.
//
// For the ideal model (Phi0, Qt, U and V do not depend on h) the proof at a step h also
// holds, with the same P and D, at every shorter step: in the form the solver uses
// (relaxationBlock: P / h and Phi^T P scaled by sqrt(h), a congruence of R), with
// s = sqrt(h' / h) <= 1, R(h') = C R(h) C - diag(0, (1 - s^2) P, 0) for C = diag(I, s I, I),
// and size(h') <= size(h).
#pragma once

#include <Eigen/Dense>
#include <string>
#include <vector>

#include "relax/dyadic.hpp"
#include "sampled/discrete_certificate.hpp"
#include "sampled/discrete_loop.hpp"

namespace obsctl::sampled {

// The loop of a model in the form above, exact: every entry is dyadic (the model's
// constants are doubles or floats, 1 / h is the rate, a double), so the proof's products
// need no gcd. Throws std::invalid_argument for a model whose entries are not dyadic.
struct DiscreteLft {
  int n = 0;            // states; the loop has 2n
  mpq_class h;          // the step
  relax::DyadicMatrix rate;  // 1 x 1: 1 / h
  relax::DyadicMatrix phi0;  // 2n x 2n: (Ad - I) / h at the box's centre
  relax::DyadicMatrix qt;    // 2n x 2n: W / h = T^T M+ T
  std::vector<relax::DyadicMatrix> u;  // 2n x 1 each, in multiplier order: a_c, a_o, b
  std::vector<relax::DyadicMatrix> v;  // 1 x 2n each
  Eigen::VectorXd z0;
  std::size_t fCount = 0, gCount = 0;  // q and r
  std::size_t terms() const { return u.size(); }
};

DiscreteLft discreteLft(const DiscreteModel& model, const Eigen::MatrixXd& Mplus, const Eigen::VectorXd& z0);

// The certificate for P (2n square, exactly symmetric) and multiplier D (2q + r entries).
// check has one VertexReport standing for every point of the box (its margin is m, its
// size the bound above); rho has one entry, rhoMax: V(z+) <= rhoMax V(z) on the whole box,
// the better of 1 - h m / lambda (lambda I - P > 0 proven) and 1 - h l with
// R + l diag(P, 0) < 0 proven (the same multiplier).
DiscreteCertificate certifyDiscreteRelaxed(const DiscreteLft& loop, const Eigen::MatrixXd& P, const Eigen::VectorXd& D,
                                           double requiredRelativeMargin);

// The same proof, yes or no, without the decrease rate (for the rate range).
bool provenDiscreteRelaxed(const DiscreteLft& loop, const Eigen::MatrixXd& P, const Eigen::VectorXd& D,
                           double requiredRelativeMargin);

// The relaxation's blocks in double, in the √h form the solver uses and the estimates
// need: R_h = [[He(P Phi0) + Qt + V^T D V, -√h Phi0^T P, U1], [., -P, -√h U1], [., ., -D]],
// U1's columns P u_k. All in double from the exact pieces.
struct DiscreteLftDouble {
  Eigen::MatrixXd phi0, qt, U, V;  // U: 2n x nd (u_k), V: nd x 2n (v_k)
  double h = 0.0;
};
DiscreteLftDouble toDouble(const DiscreteLft& loop);
Eigen::MatrixXd relaxationBlock(const DiscreteLftDouble& loop, const Eigen::MatrixXd& P, const Eigen::VectorXd& D, double h);

// A bound on ||D(delta)||_F over the box at step h (double, rounded up), growing with h.
double decreaseSizeBound(const DiscreteLftDouble& loop, const Eigen::MatrixXd& P, double h);

// The largest m with R_h + m diag(I, 0) <= 0 (double estimate; negative when none).
double marginEstimate(const Eigen::MatrixXd& R, int n2);

}  // namespace obsctl::sampled
