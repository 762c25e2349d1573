// CSDP backend: the LMI problem is CSDP's dual, solved by easy_sdp() in an isolated child.
#include <algorithm>
#include <cctype>
#include <chrono>
#include <clocale>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iomanip>
#include <map>
#include <new>
#include <sstream>
#include <stdexcept>
#include <system_error>
#include <type_traits>

#include "solver/blas_threads.hpp"
#include "solver/infeasibility_certificate.hpp"
#include "solver/isolation.hpp"
#include "solver/sdp.hpp"

#include <csdp/declarations.h>

// The Debian build of libsdp (6.2.0) has int constraint indices (its header has no NOSHORTS
// switch; the library stores them with 4-byte moves) and 32-bit ijtok arithmetic (no
// BIT64), so no defines are needed; these pin the layout the library was checked against.
static_assert(std::is_same_v<decltype(sparseblock::iindices), int*> &&
                  std::is_same_v<decltype(sparseblock::jindices), int*>,
              "libsdp stores constraint indices as int");
static_assert(offsetof(sparseblock, entries) == 16 && offsetof(sparseblock, iindices) == 24 &&
                  offsetof(sparseblock, jindices) == 32 && offsetof(sparseblock, numentries) == 40 &&
                  offsetof(sparseblock, blocknum) == 44,
              "sparseblock layout differs from the one libsdp was built with");
static_assert(sizeof(blockrec) == 16 && offsetof(blockrec, blockcategory) == 8,
              "blockrec layout differs from the one libsdp was built with");

namespace obsctl::solver {
namespace {

// ---------------------------------------------------------------------------------------
// Input checks and the reduction to what CSDP accepts.

// Relative asymmetry accepted as rounding (a product T^T M T is not exactly symmetric);
// anything larger is a caller's bug that CSDP would silently symmetrise away.
constexpr double kSymmetryTolerance = 1e-9;

std::string blockName(std::size_t b) { return "SDP block " + std::to_string(b); }

void checkFinite(double v, const std::string& where) {
  if (!std::isfinite(v)) throw std::invalid_argument(where + ": non-finite entry");
}

void checkSymmetric(const Eigen::MatrixXd& m, const std::string& where) {
  const double scale = std::max(1.0, m.cwiseAbs().maxCoeff());
  if ((m - m.transpose()).cwiseAbs().maxCoeff() > kSymmetryTolerance * scale)
    throw std::invalid_argument(where + " is not symmetric");
}

void checkSymmetric(const Eigen::SparseMatrix<double>& m, const std::string& where) {
  const Eigen::SparseMatrix<double> t = m.transpose();
  const Eigen::SparseMatrix<double> d = m - t;
  double scale = 1.0;
  double asym = 0.0;
  for (int k = 0; k < m.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(m, k); it; ++it) {
      checkFinite(it.value(), where);
      scale = std::max(scale, std::abs(it.value()));
    }
  for (int k = 0; k < d.outerSize(); ++k)
    for (Eigen::SparseMatrix<double>::InnerIterator it(d, k); it; ++it)
      asym = std::max(asym, std::abs(it.value()));
  if (asym > kSymmetryTolerance * scale) throw std::invalid_argument(where + " is not symmetric");
}

void validate(const SdpProblem& p, const SdpOptions& options) {
  if (!(options.tolerance > 0.0) || !std::isfinite(options.tolerance))
    throw std::invalid_argument("SDP options: tolerance must be positive and finite");
  if (options.maxIterations < 1)
    throw std::invalid_argument("SDP options: maxIterations must be at least 1");
  if (p.numVariables <= 0 || p.blocks.empty())
    throw std::invalid_argument("empty SDP: it needs at least one variable and one block");
  if (p.objective.size() != p.numVariables)
    throw std::invalid_argument("SDP objective has " + std::to_string(p.objective.size()) +
                                " entries for " + std::to_string(p.numVariables) + " variables");
  for (Eigen::Index i = 0; i < p.objective.size(); ++i) checkFinite(p.objective[i], "SDP objective");
  for (std::size_t b = 0; b < p.blocks.size(); ++b) {
    const LmiBlock& block = p.blocks[b];
    const std::string name = blockName(b);
    if (block.size <= 0) throw std::invalid_argument(name + " has size " + std::to_string(block.size));
    if (block.constant.rows() != block.size || block.constant.cols() != block.size)
      throw std::invalid_argument(name + ": constant is " + std::to_string(block.constant.rows()) + "x" +
                                  std::to_string(block.constant.cols()) + ", expected size " +
                                  std::to_string(block.size));
    for (Eigen::Index i = 0; i < block.constant.size(); ++i) checkFinite(block.constant.data()[i], name);
    checkSymmetric(block.constant, name + ": constant");
    for (const auto& [var, coefficient] : block.coefficients) {
      const std::string where = name + ": coefficient of variable " + std::to_string(var);
      if (var < 0 || var >= p.numVariables)
        throw std::invalid_argument(name + ": variable index " + std::to_string(var) + " out of range");
      if (coefficient.rows() != block.size || coefficient.cols() != block.size)
        throw std::invalid_argument(where + " has the wrong size");
      checkSymmetric(coefficient, where);
    }
  }
}

using Entries = std::map<std::pair<int, int>, double>;  // 1-based (i, j), i <= j

// The problem CSDP is given: only variables with a nonzero coefficient somewhere (CSDP
// exit()s on an empty constraint), symmetrised data, C = -F0.
struct Reduced {
  std::vector<int> blockSizes;
  std::vector<Eigen::MatrixXd> c;          // per block
  std::vector<int> active;                 // CSDP constraint j+1 is variable active[j]
  std::vector<std::map<int, Entries>> a;   // per constraint: block (1-based) -> entries
  std::vector<int> freeWithCost;           // variables in no block but with nonzero cost
};

Reduced reduce(const SdpProblem& p) {
  Reduced r;
  std::vector<std::map<int, Entries>> byVariable(static_cast<std::size_t>(p.numVariables));
  for (std::size_t b = 0; b < p.blocks.size(); ++b) {
    const LmiBlock& block = p.blocks[b];
    r.blockSizes.push_back(block.size);
    r.c.push_back(-0.5 * (block.constant + block.constant.transpose()));
    const int blockNum = static_cast<int>(b) + 1;
    for (const auto& [var, coefficient] : block.coefficients) {
      Entries& entries = byVariable[static_cast<std::size_t>(var)][blockNum];
      for (int k = 0; k < coefficient.outerSize(); ++k)
        for (Eigen::SparseMatrix<double>::InnerIterator it(coefficient, k); it; ++it) {
          const int i = static_cast<int>(it.row()) + 1;
          const int j = static_cast<int>(it.col()) + 1;
          // Half of each off-diagonal entry goes to the upper triangle: the average of F and
          // F^T, which is what CSDP's upper-triangle storage means.
          if (i == j)
            entries[{i, i}] += it.value();
          else
            entries[{std::min(i, j), std::max(i, j)}] += 0.5 * it.value();
        }
    }
  }
  for (int var = 0; var < p.numVariables; ++var) {
    auto& blocks = byVariable[static_cast<std::size_t>(var)];
    for (auto bit = blocks.begin(); bit != blocks.end();) {
      Entries& entries = bit->second;
      for (auto eit = entries.begin(); eit != entries.end();)
        eit = (eit->second == 0.0) ? entries.erase(eit) : std::next(eit);
      bit = entries.empty() ? blocks.erase(bit) : std::next(bit);
    }
    if (!blocks.empty()) {
      r.active.push_back(var);
      r.a.push_back(std::move(blocks));
    } else if (p.objective[var] != 0.0) {
      r.freeWithCost.push_back(var);
    }
  }
  return r;
}

// ---------------------------------------------------------------------------------------
// CSDP data, owned by the parent and released with CSDP's own free_prob().

[[noreturn]] void throwBadAlloc() { throw std::bad_alloc(); }

template <typename T>
T* callocOrThrow(std::size_t count) {
  void* p = std::calloc(count, sizeof(T));
  if (p == nullptr) throwBadAlloc();
  return static_cast<T*>(p);
}

class CsdpData {
 public:
  CsdpData() = default;
  CsdpData(const CsdpData&) = delete;
  CsdpData& operator=(const CsdpData&) = delete;
  ~CsdpData() { free_prob(n_, k_, C_, a_, constraints_, X_, y_, Z_); }

  // Every allocation is linked into the structure before the next one, so a throw leaves
  // something free_prob() can release.
  void build(const Reduced& r, bool withObjective, const Eigen::VectorXd& objective) {
    const int nblocks = static_cast<int>(r.blockSizes.size());
    C_.blocks = callocOrThrow<blockrec>(static_cast<std::size_t>(nblocks) + 1);
    for (int b = 0; b <= nblocks; ++b) C_.blocks[b].blockcategory = MATRIX;
    C_.nblocks = nblocks;
    n_ = 0;
    for (int b = 1; b <= nblocks; ++b) {
      const int size = r.blockSizes[static_cast<std::size_t>(b - 1)];
      const Eigen::MatrixXd& c = r.c[static_cast<std::size_t>(b - 1)];
      blockrec& block = C_.blocks[b];
      block.blocksize = size;
      block.data.mat = callocOrThrow<double>(static_cast<std::size_t>(size) * static_cast<std::size_t>(size));
      for (int j = 1; j <= size; ++j)
        for (int i = 1; i <= size; ++i) block.data.mat[ijtok(i, j, size)] = c(i - 1, j - 1);
      n_ += size;
    }

    const int k = static_cast<int>(r.active.size());
    a_ = callocOrThrow<double>(static_cast<std::size_t>(k) + 1);
    for (int j = 1; j <= k; ++j)
      a_[j] = withObjective ? objective[r.active[static_cast<std::size_t>(j - 1)]] : 0.0;

    constraints_ = callocOrThrow<constraintmatrix>(static_cast<std::size_t>(k) + 1);
    k_ = k;
    for (int j = 1; j <= k; ++j) {
      // Prepending leaves the blocks in descending order, as in CSDP's own example.
      for (const auto& [blockNum, entries] : r.a[static_cast<std::size_t>(j - 1)]) {
        auto* sb = callocOrThrow<sparseblock>(1);
        sb->next = constraints_[j].blocks;
        constraints_[j].blocks = sb;
        const std::size_t count = entries.size();
        sb->entries = callocOrThrow<double>(count + 1);
        sb->iindices = callocOrThrow<int>(count + 1);
        sb->jindices = callocOrThrow<int>(count + 1);
        sb->numentries = static_cast<int>(count);
        sb->blocknum = blockNum;
        sb->blocksize = r.blockSizes[static_cast<std::size_t>(blockNum - 1)];
        sb->constraintnum = j;
        int e = 1;
        for (const auto& [ij, value] : entries) {
          sb->iindices[e] = ij.first;
          sb->jindices[e] = ij.second;
          sb->entries[e] = value;
          ++e;
        }
      }
    }
  }

  int n() const { return n_; }
  int k() const { return k_; }
  // Only ever called in the child: CSDP rewrites the constraint lists (sorting, cross
  // links) and allocates X, y, Z there, so the parent's copy stays as built.
  int solve(double& pobj, double& dobj, double*& y) {
    initsoln(n_, k_, C_, a_, constraints_, &X_, &y_, &Z_);
    const int code = easy_sdp(n_, k_, C_, a_, constraints_, 0.0, &X_, &y_, &Z_, &pobj, &dobj);
    y = y_;
    return code;
  }
  // Block b (1-based) of X or Z after solve(), column-major (size x size, symmetric).
  const double* xBlock(int b) const { return X_.blocks[b].data.mat; }
  const double* zBlock(int b) const { return Z_.blocks[b].data.mat; }
  int blockCount() const { return C_.nblocks; }
  int blockSize(int b) const { return C_.blocks[b].blocksize; }

 private:
  int n_ = 0;
  int k_ = 0;
  blockmatrix C_{0, nullptr};
  double* a_ = nullptr;
  constraintmatrix* constraints_ = nullptr;
  blockmatrix X_{0, nullptr};
  double* y_ = nullptr;
  blockmatrix Z_{0, nullptr};
};

// ---------------------------------------------------------------------------------------
// One CSDP run in a child process.

// Sent from child to parent: this header, then k doubles of y (CSDP's y[1..k]), then for
// every block its X and then its Z, each size * size doubles in column-major order.
struct WireHeader {
  std::uint32_t magic;
  std::int32_t code;
  std::int32_t k;
  std::int32_t reserved;
  double pobj;
  double dobj;
  double seconds;
};
constexpr std::uint32_t kWireMagic = 0x50445343u;  // "CSDP"

struct RunOutcome {
  bool crashed = false;
  std::string crash;  // why, when crashed
  int code = -1;
  double pobj = 0.0;
  double dobj = 0.0;
  Eigen::VectorXd y;  // CSDP's y, 0-based
  std::vector<Eigen::MatrixXd> X, Z;
  int iterations = 0;
  double seconds = 0.0;
  std::string note;  // how the retry went, when there was one
};

std::string paramFile(const SdpOptions& options, bool perturb) {
  std::ostringstream s;
  s << std::setprecision(17);
  // Every parameter is written so that none comes from CSDP's compiled-in defaults by
  // accident; printlevel 1 is the lowest that prints the "Iter:" lines.
  s << "axtol=" << options.tolerance << "\n"
    << "atytol=" << options.tolerance << "\n"
    << "objtol=" << options.tolerance << "\n"
    << "pinftol=1.0e8\n"
    << "dinftol=1.0e8\n"
    << "maxiter=" << options.maxIterations << "\n"
    << "minstepfrac=0.90\n"
    << "maxstepfrac=0.97\n"
    << "minstepp=1.0e-8\n"
    << "minstepd=1.0e-8\n"
    << "usexzgap=1\n"
    << "tweakgap=0\n"
    << "affine=0\n"
    << "printlevel=1\n"
    << "perturbobj=" << (perturb ? 1 : 0) << "\n"
    << "fastmode=0\n";
  return s.str();
}

int lastIteration(const std::string& output) {
  int last = 0;
  std::istringstream lines(output);
  std::string line;
  while (std::getline(lines, line)) {
    int iter = 0;
    if (std::sscanf(line.c_str(), "Iter: %d", &iter) == 1) last = std::max(last, iter);
  }
  return last;
}

std::string lastLine(const std::string& output) {
  std::istringstream lines(output);
  std::string line;
  std::string last;
  while (std::getline(lines, line))
    if (line.find_first_not_of(" \t\r") != std::string::npos) last = line;
  while (!last.empty() && std::isspace(static_cast<unsigned char>(last.back()))) last.pop_back();
  return last;
}

std::string csdpExitMeaning(int code) {
  switch (code) {
    case 205: return " (CSDP: storage allocation failed)";
    case 206: return " (CSDP: invalid input)";
    default: return "";
  }
}

RunOutcome runCsdpOnce(const Reduced& r, bool withObjective, const Eigen::VectorXd& objective,
                       const SdpOptions& options, bool perturb) {
  CsdpData data;
  data.build(r, withObjective, objective);

  auto body = [&data](int resultFd) {
    // CSDP reads param.csdp with fscanf("%le"): a parent that set a locale with a decimal
    // comma must not change what it reads.
    std::setlocale(LC_NUMERIC, "C");
    limitBlasThreads();
    const auto start = std::chrono::steady_clock::now();
    double pobj = 0.0;
    double dobj = 0.0;
    double* y = nullptr;
    const int code = data.solve(pobj, dobj, y);
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::fflush(stdout);
    WireHeader header{kWireMagic, code, data.k(), 0, pobj, dobj, seconds};
    if (!detail::writeAll(resultFd, &header, sizeof header)) return;
    if (y == nullptr) return;
    if (!detail::writeAll(resultFd, y + 1, sizeof(double) * static_cast<std::size_t>(data.k()))) return;
    for (int b = 1; b <= data.blockCount(); ++b) {
      const std::size_t count = static_cast<std::size_t>(data.blockSize(b)) * static_cast<std::size_t>(data.blockSize(b));
      if (!detail::writeAll(resultFd, data.xBlock(b), sizeof(double) * count)) return;
      if (!detail::writeAll(resultFd, data.zBlock(b), sizeof(double) * count)) return;
    }
  };

  RunOutcome outcome;
  detail::IsolatedRun run;
  try {
    run = detail::runIsolated({{"param.csdp", paramFile(options, perturb)}}, body, options.verbose);
  } catch (const std::system_error& e) {
    outcome.crashed = true;
    outcome.crash = std::string("could not run CSDP in a child process: ") + e.what();
    return outcome;
  }
  outcome.iterations = lastIteration(run.output);
  outcome.seconds = run.seconds;

  std::size_t matrixDoubles = 0;
  for (int size : r.blockSizes) matrixDoubles += 2 * static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
  const std::size_t expected =
      sizeof(WireHeader) + sizeof(double) * (static_cast<std::size_t>(data.k()) + matrixDoubles);
  WireHeader header{};
  if (run.result.size() >= sizeof header) std::memcpy(&header, run.result.data(), sizeof header);
  const bool complete = run.result.size() == expected && header.magic == kWireMagic && header.k == data.k();
  if (!(run.exited && run.exitCode == 0 && complete)) {
    outcome.crashed = true;
    outcome.crash = "the CSDP process " + detail::describeEnd(run) +
                    (run.exited ? csdpExitMeaning(run.exitCode) : std::string()) +
                    (complete ? "" : " without sending a result");
    const std::string said = lastLine(run.output);
    if (!said.empty()) outcome.crash += "; its last output: \"" + said + "\"";
    return outcome;
  }
  outcome.code = header.code;
  outcome.pobj = header.pobj;
  outcome.dobj = header.dobj;
  outcome.seconds = header.seconds;
  outcome.y.resize(data.k());
  const char* at = run.result.data() + sizeof header;
  if (data.k() > 0) std::memcpy(outcome.y.data(), at, sizeof(double) * static_cast<std::size_t>(data.k()));
  at += sizeof(double) * static_cast<std::size_t>(data.k());
  for (int size : r.blockSizes) {
    const std::size_t bytes = sizeof(double) * static_cast<std::size_t>(size) * static_cast<std::size_t>(size);
    for (auto* target : {&outcome.X, &outcome.Z}) {
      target->emplace_back(size, size);  // column-major, as CSDP's ijtok
      std::memcpy(target->back().data(), at, bytes);
      at += bytes;
    }
  }
  return outcome;
}

// ---------------------------------------------------------------------------------------
// Return codes, from CSDP's sdp.c. CSDP's primal is max tr(C X) s.t. A(X) = a, X >= 0; our
// LMI is its dual, min a^T y s.t. sum y_i A_i - C = Z >= 0.

std::string csdpMeaning(int code) {
  switch (code) {
    case 0: return "solved to the requested tolerances";
    case 1: return "primal infeasible: a direction d with sum d_i F_i >= 0 and c^T d < 0";
    case 2: return "dual infeasible: X >= 0 with tr(F_i X) = 0 and tr(F0 X) < 0 proves the LMI empty";
    case 3: return "solved with reduced accuracy";
    case 4: return "maximum iterations reached";
    case 5: return "stuck at edge of primal feasibility";
    case 6: return "stuck at edge of dual feasibility";
    case 7: return "lack of progress";
    case 8: return "X, Z or O was singular";
    case 9: return "NaN or Inf values detected";
    case 10: return "stopped by a signal";
    default: return "unknown return code";
  }
}

SdpStatus statusOf(int code) {
  switch (code) {
    case 0: return SdpStatus::Optimal;
    case 1: return SdpStatus::Unbounded;
    case 2: return SdpStatus::Infeasible;
    case 3: return SdpStatus::NearOptimal;
    case 4: return SdpStatus::MaxIterations;
    case 10: return SdpStatus::Crashed;
    default: return SdpStatus::NumericalFailure;
  }
}

std::string describeCode(int code) { return "CSDP code " + std::to_string(code) + " (" + csdpMeaning(code) + ")"; }

// Conclusive answers first, then reduced accuracy, then failures.
int rank(const RunOutcome& run) {
  if (run.crashed) return 4;
  if (run.code >= 0 && run.code <= 2) return 0;
  if (run.code == 3) return 1;
  return 2;
}

// CSDP's default objective perturbation (perturbobj=1) is a heuristic for problems whose
// optimal set is unbounded; on some small well-posed LMIs it stalls instead (the first
// test problem, min t s.t. [[t,1],[1,1]] >= 0, stops with code 5 near t = 1, and solves
// with perturbobj=0). So a failed or inaccurate run is repeated once without it, and the
// better of the two is kept. An iteration limit (code 4) is the caller's and not retried.
RunOutcome runCsdp(const Reduced& r, bool withObjective, const Eigen::VectorXd& objective,
                   const SdpOptions& options) {
  RunOutcome first = runCsdpOnce(r, withObjective, objective, options, true);
  if (first.crashed || first.code == 0 || first.code == 1 || first.code == 2 || first.code == 4) return first;
  RunOutcome second = runCsdpOnce(r, withObjective, objective, options, false);
  const int iterations = first.iterations + second.iterations;
  const double seconds = first.seconds + second.seconds;
  RunOutcome kept;
  if (rank(second) < rank(first)) {
    kept = std::move(second);
    kept.note = "reached without objective perturbation after " + describeCode(first.code) + " with it";
  } else {
    kept = std::move(first);
    kept.note = second.crashed ? "a retry without objective perturbation failed: " + second.crash
                               : "a retry without objective perturbation gave " + describeCode(second.code);
  }
  kept.iterations = iterations;
  kept.seconds = seconds;
  return kept;
}

std::string describeRun(const RunOutcome& run) {
  return describeCode(run.code) + (run.note.empty() ? "" : ", " + run.note);
}

Eigen::VectorXd expand(const Reduced& r, const Eigen::VectorXd& yc, int numVariables) {
  Eigen::VectorXd y = Eigen::VectorXd::Zero(numVariables);
  for (std::size_t j = 0; j < r.active.size(); ++j) y[r.active[j]] = yc[static_cast<Eigen::Index>(j)];
  return y;
}

// Whether the LMI set is nonempty, asked of CSDP with a zero objective (a pure feasibility
// problem, for which CSDP cannot answer code 1). Used to turn a recession direction into a
// claim of unboundedness, which needs a feasible point as well.
struct FeasibilityCheck {
  enum class Answer { Feasible, Infeasible, Unknown } answer = Answer::Unknown;
  std::string text;
  int iterations = 0;
  double seconds = 0.0;
  std::vector<Eigen::MatrixXd> X;  // CSDP's certificate when Infeasible
};

FeasibilityCheck checkFeasible(const Reduced& r, const SdpOptions& options) {
  FeasibilityCheck check;
  const RunOutcome run = runCsdp(r, false, Eigen::VectorXd(), options);
  check.iterations = run.iterations;
  check.seconds = run.seconds;
  if (run.crashed) {
    check.text = "feasibility check failed: " + run.crash;
    return check;
  }
  check.text = "feasibility check: " + describeRun(run);
  if (run.code == 0 || run.code == 3) check.answer = FeasibilityCheck::Answer::Feasible;
  if (run.code == 2) check.answer = FeasibilityCheck::Answer::Infeasible;
  check.X = run.X;
  return check;
}

// No variable has a nonzero coefficient: the LMI is F0 >= 0, decided by eigenvalues.
SdpResult solveConstant(const SdpProblem& p, const Reduced& r, const SdpOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  SdpResult result;
  double worst = 0.0;
  std::size_t worstBlock = 0;
  for (std::size_t b = 0; b < r.c.size(); ++b) {
    const Eigen::MatrixXd f0 = -r.c[b];
    const double scale = std::max(1.0, f0.cwiseAbs().maxCoeff());
    const double lowest = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(f0, Eigen::EigenvaluesOnly).eigenvalues()[0];
    if (lowest / scale < worst) {
      worst = lowest / scale;
      worstBlock = b;
    }
  }
  result.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::string prefix = "no variable appears in any block; ";
  if (worst < -options.tolerance) {
    result.status = SdpStatus::Infeasible;
    result.message = prefix + "the constant of " + blockName(worstBlock) +
                     " has a negative eigenvalue (relative " + std::to_string(worst) + "): the LMI is empty";
    // The certificate is v v^T for that eigenvector: tr(F0 v v^T) = v^T F0 v < 0.
    for (std::size_t b = 0; b < r.c.size(); ++b) result.X.push_back(Eigen::MatrixXd::Zero(r.blockSizes[b], r.blockSizes[b]));
    const Eigen::VectorXd v =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(-r.c[worstBlock]).eigenvectors().col(0);
    result.X[worstBlock] = v * v.transpose();
    return result;
  }
  if (!r.freeWithCost.empty()) {
    result.status = SdpStatus::Unbounded;
    result.message = prefix + "F0 >= 0 and variable " + std::to_string(r.freeWithCost.front()) +
                     " has a nonzero cost: unbounded below";
    return result;
  }
  result.status = SdpStatus::Optimal;
  result.y = Eigen::VectorXd::Zero(p.numVariables);
  result.message = prefix + "F0 >= 0, every y is optimal with objective 0; y = 0 reported";
  return result;
}

class CsdpSolver final : public SdpSolver {
 public:
  std::string name() const override { return "CSDP (Debian libsdp)"; }

  SdpResult solve(const SdpProblem& problem, const SdpOptions& options) const override {
    validate(problem, options);
    const Reduced r = reduce(problem);
    if (r.active.empty()) {
      SdpResult constant = solveConstant(problem, r, options);
      proveInfeasibility(problem, options, constant);
      return constant;
    }

    SdpResult result;
    if (!r.freeWithCost.empty()) {
      // A variable in no block is free, so a nonzero cost on it makes any feasible LMI
      // unbounded; only feasibility is left to decide.
      const FeasibilityCheck check = checkFeasible(r, options);
      result.iterations = check.iterations;
      result.seconds = check.seconds;
      const std::string prefix = "variable " + std::to_string(r.freeWithCost.front()) +
                                 " appears in no block but has a nonzero cost; " + check.text;
      switch (check.answer) {
        case FeasibilityCheck::Answer::Feasible:
          result.status = SdpStatus::Unbounded;
          result.message = prefix + ": unbounded below";
          break;
        case FeasibilityCheck::Answer::Infeasible:
          result.status = SdpStatus::Infeasible;
          result.message = prefix + ": the LMI is empty";
          result.X = check.X;
          break;
        case FeasibilityCheck::Answer::Unknown:
          result.status = SdpStatus::NumericalFailure;
          result.message = prefix + ": no conclusion";
          break;
      }
      proveInfeasibility(problem, options, result);
      return result;
    }

    const RunOutcome run = runCsdp(r, true, problem.objective, options);
    result.iterations = run.iterations;
    result.seconds = run.seconds;
    if (run.crashed) {
      result.status = SdpStatus::Crashed;
      result.message = run.crash;
      return result;
    }
    result.solverCode = run.code;
    result.status = statusOf(run.code);
    result.message = describeRun(run);
    // Codes 1 and 2 return certificates (a direction, or X), not a point; every other code
    // returns CSDP's best iterate.
    if (run.code != 1 && run.code != 2) {
      result.y = expand(r, run.y, problem.numVariables);
      result.primalObjective = run.pobj;
      result.dualObjective = run.dobj;
    }
    if (run.code != 1) {
      result.X = run.X;
      result.Z = run.Z;
    }
    if (run.code == 1) {
      // The direction alone also exists when the LMI is empty; unbounded needs a point.
      const FeasibilityCheck check = checkFeasible(r, options);
      result.iterations += check.iterations;
      result.seconds += check.seconds;
      result.message += "; " + check.text;
      switch (check.answer) {
        case FeasibilityCheck::Answer::Feasible:
          result.message += ": unbounded below";
          break;
        case FeasibilityCheck::Answer::Infeasible:
          result.status = SdpStatus::Infeasible;
          result.message += ": the LMI is empty";
          result.X = check.X;
          break;
        case FeasibilityCheck::Answer::Unknown:
          result.status = SdpStatus::NumericalFailure;
          result.message += ": no conclusion";
          break;
      }
    }
    proveInfeasibility(problem, options, result);
    return result;
  }

 private:
  // CSDP's claim is checked exactly before anyone relies on it.
  static void proveInfeasibility(const SdpProblem& problem, const SdpOptions& options, SdpResult& result) {
    if (result.status != SdpStatus::Infeasible) return;
    if (!options.checkInfeasibility) {
      result.certificateCheck = "certificate not checked (SdpOptions::checkInfeasibility off)";
      return;
    }
    const InfeasibilityProof proof = checkInfeasibilityCertificate(problem, result.X);
    result.infeasibilityProven = proof.proven;
    result.certificateCheck = proof.account;
  }
};

}  // namespace

std::unique_ptr<SdpSolver> makeCsdpSolver() { return std::make_unique<CsdpSolver>(); }

}  // namespace obsctl::solver
