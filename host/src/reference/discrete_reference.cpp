#include "reference/discrete_reference.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "codegen/header_writer.hpp"
#include "reference/c_compiler.hpp"
#include "reference/loop_sources.hpp"
#include "reference/shared_library.hpp"
#include "reference/temp_dir.hpp"
#include "spec/noise_scenarios.hpp"

namespace obsctl::reference {
namespace {

using InfoFn = void (*)(std::int32_t*, std::int32_t*, std::int32_t*, std::int32_t*, std::int32_t*);

struct Collector {
  trajectory::Trajectory* out;
  double rate;
};

extern "C" void collectRow(void* ctx, std::uint32_t step, const double* v) {
  auto* c = static_cast<Collector*>(ctx);
  trajectory::Trajectory& t = *c->out;
  trajectory::Sample s;
  s.seq = static_cast<std::uint32_t>(t.samples.size());
  s.step = step;
  s.t = static_cast<double>(step) / c->rate;
  const auto n = static_cast<std::size_t>(t.n), m = static_cast<std::size_t>(t.m), p = static_cast<std::size_t>(t.p);
  s.x.assign(v, v + n);
  s.xhat.assign(v + n, v + 2 * n);
  s.u.assign(v + 2 * n, v + 2 * n + m);
  s.y.assign(v + 2 * n + m, v + 2 * n + m + p);
  t.samples.push_back(std::move(s));
}

}  // namespace

DiscreteReference::DiscreteReference(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                     Precision precision, const std::string& compiler)
    : n_(spec.n()), m_(spec.m()), p_(spec.p()), rate_(spec.firmware.rateHz) {
  if (precision == Precision::Fixed) {
    const Eigen::VectorXd peaks = loopPeaks(spec, K, L, defaultPeakSteps(spec), compiler);
    build(spec, K, L, precision, &peaks, compiler);
  } else {
    build(spec, K, L, precision, nullptr, compiler);
  }
}

DiscreteReference::DiscreteReference(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                     const Eigen::VectorXd& peaks, const std::string& compiler)
    : n_(spec.n()), m_(spec.m()), p_(spec.p()), rate_(spec.firmware.rateHz) {
  build(spec, K, L, Precision::Fixed, &peaks, compiler);
}

DiscreteReference::DiscreteReference(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                     Precision precision, const Eigen::VectorXd* peaks, const LoopExtras& extras,
                                     const std::string& compiler)
    : n_(spec.n()), m_(spec.m()), p_(spec.p()), rate_(spec.firmware.rateHz) {
  if (precision == Precision::Fixed && peaks == nullptr)
    throw std::logic_error("DiscreteReference: the fixed step needs the peaks its formats are sized from");
  build(spec, K, L, precision, precision == Precision::Fixed ? peaks : nullptr, compiler, extras);
}

void DiscreteReference::build(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                              Precision precision, const Eigen::VectorXd* peaks, const std::string& compiler,
                              const LoopExtras& extras) {
  TempDir dir("obsctl-reference");
  // The header as the spec's firmware would get it, with the fixed step when asked for;
  // which step is compiled is chosen here, whatever the spec's firmware.arithmetic.
  Spec asBuilt = spec;
  asBuilt.firmware.arithmetic = precision == Precision::Fixed ? "fixed" : "float";
  dir.write("obsctl_gains.h", codegen::gainsHeader(asBuilt, K, L, peaks));
  std::vector<std::string> args = {"-O2", "-std=c11", "-shared", "-fPIC", "-fvisibility=hidden",
                                   // as the firmware and the in-tree loop libraries: no fused
                                   // multiply-add, so float results are the chip's bit for bit
                                   "-ffp-contract=off", "-I" + dir.path().string(), "-I" + (dir.path() / "loop").string()};
  if (precision == Precision::Double) args.push_back("-DOBSCTL_REAL_DOUBLE");
  args.push_back(precision == Precision::Fixed ? "-DOBSCTL_ARITHMETIC=OBSCTL_ARITHMETIC_FIXED"
                                               : "-DOBSCTL_ARITHMETIC=OBSCTL_ARITHMETIC_FLOAT");
  for (const SourceFile& f : loopSources()) {
    dir.write(f.path, f.text);
    const std::string path = f.path;
    if (path.size() > 2 && path.compare(path.size() - 2, 2, ".c") == 0) args.push_back((dir.path() / path).string());
  }
  for (const auto& [path, text] : extras.sources) {
    dir.write(path, text);
    args.push_back((dir.path() / path).string());
  }
  args.insert(args.end(), extras.flags.begin(), extras.flags.end());
  const std::string so = (dir.path() / "libobsctl_reference.so").string();
  args.insert(args.end(), {"-o", so, "-lm"});
  runCompiler(compilerCommand(compiler), args, dir.path());
  // Loaded before the folder goes: the mapping outlives the file.
  library_ = std::make_unique<SharedLibrary>(so);

  std::int32_t n = 0, m = 0, p = 0, bytes = 0, fixed = 0;
  reinterpret_cast<InfoFn>(library_->symbol("obsctl_ref_info"))(&n, &m, &p, &bytes, &fixed);
  const int want = precision == Precision::Double ? 8 : 4;
  if (n != n_ || m != m_ || p != p_ || bytes != want || (fixed != 0) != (precision == Precision::Fixed))
    throw std::runtime_error("the compiled reference does not match the spec's dimensions or number type");
  run_ = reinterpret_cast<RunFn>(library_->symbol("obsctl_ref_run"));
  saturations_ = reinterpret_cast<std::uint32_t (*)()>(library_->symbol("obsctl_ref_saturations"));
}

std::uint32_t DiscreteReference::saturations() const { return saturations_(); }

std::uint32_t defaultPeakSteps(const Spec& spec) {
  return static_cast<std::uint32_t>(std::llround(10.0 * spec.firmware.rateHz));
}

Eigen::VectorXd loopPeaks(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L, std::uint32_t steps,
                          const std::string& compiler) {
  const DiscreteReference ref(spec, K, L, Precision::Double, compiler);
  const int n = spec.n(), m = spec.m(), p = spec.p();
  Eigen::VectorXd peak = Eigen::VectorXd::Zero(n + m + p);
  std::vector<double> xhatU(static_cast<std::size_t>(n + m));
  for (std::size_t s = 0; s < noiseScenarios().size(); ++s) {
    const trajectory::Trajectory t = ref.run(static_cast<int>(s), steps, 1);
    for (const trajectory::Sample& row : t.samples) {
      for (int i = 0; i < n; ++i) {
        const auto k = static_cast<std::size_t>(i);
        peak(i) = std::max({peak(i), std::fabs(row.x[k]), std::fabs(row.xhat[k])});
        xhatU[k] = row.xhat[k];
      }
      for (int j = 0; j < m; ++j) {
        peak(n + j) = std::max(peak(n + j), std::fabs(row.u[static_cast<std::size_t>(j)]));
        xhatU[static_cast<std::size_t>(n + j)] = row.u[static_cast<std::size_t>(j)];
      }
      // The innovation e = y - g(xhat, u), as the step forms it.
      for (int j = 0; j < p; ++j) {
        const double e = row.y[static_cast<std::size_t>(j)] - spec.g[static_cast<std::size_t>(j)].evaluate(xhatU);
        peak(n + m + j) = std::max(peak(n + m + j), std::fabs(e));
      }
    }
  }
  return peak;
}

DiscreteReference::~DiscreteReference() = default;

void* DiscreteReference::symbol(const char* name) const { return library_->symbol(name); }

trajectory::Trajectory DiscreteReference::run(int scenario, std::uint32_t steps, std::uint32_t decimation) const {
  trajectory::Trajectory t;
  t.n = n_;
  t.m = m_;
  t.p = p_;
  if (decimation > 0) t.samples.reserve(steps / decimation + 1);
  Collector c{&t, rate_};
  if (scenario < 0 || scenario > 255 || run_(static_cast<std::uint8_t>(scenario), steps, decimation, collectRow, &c) != 0)
    throw std::invalid_argument("reference run: no scenario " + std::to_string(scenario) + " or decimation 0");
  return t;
}

}  // namespace obsctl::reference
