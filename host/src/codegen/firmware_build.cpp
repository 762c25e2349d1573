#include "codegen/firmware_build.hpp"

#include <stdexcept>

#include "codegen/fixed_point_writer.hpp"
#include "codegen/header_writer.hpp"
#include "spec/noise_scenarios.hpp"
#include "util/sha256.hpp"

#ifndef OBSCTL_VERSION
#define OBSCTL_VERSION "unknown"
#endif

namespace obsctl::codegen {
namespace {

// As the float step starts: the header's float literal of each entry.
std::vector<double> asFloats(const Eigen::VectorXd& v) {
  std::vector<double> out;
  for (Eigen::Index i = 0; i < v.size(); ++i) out.push_back(static_cast<double>(static_cast<float>(v(i))));
  return out;
}

}  // namespace

FirmwareBuild renderFirmwareBuild(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                  const Eigen::VectorXd* peaks, const std::vector<std::string>& caveats) {
  FirmwareBuild b;
  b.header = gainsHeader(spec, K, L, peaks, caveats);
  io::FirmwareFile& f = b.firmware;
  const FirmwareSettings& fw = spec.firmware;
  f.generator = OBSCTL_VERSION;
  f.specName = spec.name;
  f.specSha256 = spec.sha256;
  f.headerSha256 = sha256Hex(b.header);
  f.n = spec.n();
  f.m = spec.m();
  f.p = spec.p();
  f.rateHz = fw.rateHz;
  f.integrator = fw.integrator;
  f.arithmetic = fw.arithmetic;
  f.fixedAvailable = peaks != nullptr;
  f.baud = fw.baud;
  f.decimation = fw.decimation;
  f.scenario = fw.scenario;
  const std::vector<NoiseScenario> scenarios = noiseScenarios(spec);
  for (std::size_t i = 0; i < scenarios.size(); ++i) {
    const NoiseScenario& s = scenarios[i];
    f.scenarios.push_back({s.name, static_cast<int>(i), s.amplitude, s.onF, s.f0, s.f1, s.sweepSeconds,
                           appliedNoise(s, fw.rateHz)});
  }
  f.pwm = fw.pwm;
  f.x0 = asFloats(spec.design.x0);
  f.xhat0 = asFloats(spec.design.xhat0);

  // The formats of what SAMPLE streams: the fixed step's raw int32s when the firmware runs
  // it, floats otherwise.
  std::optional<FixedPointStep> fixed;
  if (peaks != nullptr && fw.arithmetic == "fixed") fixed = fixedPointStep(spec, K, L, *peaks);
  const auto add = [&](const std::string& prefix, int count, const std::vector<int>* frac) {
    for (int i = 0; i < count; ++i) {
      io::NumberFormat nf;
      if (frac != nullptr) {
        nf.fixed = true;
        nf.frac = (*frac)[static_cast<std::size_t>(i)];
      }
      f.signals.push_back({prefix + std::to_string(i + 1), nf});
    }
  };
  add("x", f.n, fixed ? &fixed->xFrac : nullptr);
  add("xhat", f.n, fixed ? &fixed->xFrac : nullptr);
  add("u", f.m, fixed ? &fixed->uFrac : nullptr);
  add("y", f.p, fixed ? &fixed->yFrac : nullptr);

  if (spec.truePlant) {
    io::FirmwareTruePlant tp;
    for (Eigen::Index r = 0; r < spec.truePlant->A.rows(); ++r) {
      std::vector<double> row;
      for (Eigen::Index c = 0; c < spec.truePlant->A.cols(); ++c) row.push_back(spec.truePlant->A(r, c));
      tp.A.push_back(row);
    }
    tp.parameters = spec.truePlant->parameters;
    f.truePlant = tp;
  }
  f.caveats = caveats;
  return b;
}

}  // namespace obsctl::codegen
