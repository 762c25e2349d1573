#include "reference/discrete_reference.hpp"

#include <stdexcept>

#include "reference/c_compiler.hpp"
#include "reference/loop_sources.hpp"
#include "reference/shared_library.hpp"
#include "reference/temp_dir.hpp"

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

DiscreteReference::DiscreteReference(const LoopHeader& header, Precision precision, const LoopExtras& extras,
                                     const std::string& compiler)
    : n_(header.n), m_(header.m), p_(header.p), rate_(header.rateHz) {
  TempDir dir("obsctl-reference");
  dir.write("obsctl_gains.h", header.text);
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
    throw std::runtime_error("the compiled reference does not match its header's dimensions or number type");
  run_ = reinterpret_cast<RunFn>(library_->symbol("obsctl_ref_run"));
  saturations_ = reinterpret_cast<std::uint32_t (*)()>(library_->symbol("obsctl_ref_saturations"));
}

DiscreteReference::DiscreteReference(DiscreteReference&&) noexcept = default;
DiscreteReference& DiscreteReference::operator=(DiscreteReference&&) noexcept = default;

std::uint32_t DiscreteReference::saturations() const { return saturations_(); }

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
