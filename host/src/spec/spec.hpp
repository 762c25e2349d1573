// The plant and design specification, as read from a TOML file (schema: docs/spec.md).
#pragma once

#include <Eigen/Dense>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "spec/pwm_channel.hpp"
#include "symbolic/expression.hpp"

namespace obsctl {

// A bound the user asserts for one Jacobian entry d fun_row / d x_col (1-based in the file,
// 0-based here). It is checked against the expression and refused when provably too narrow.
struct JacobianBound {
  char function = 'f';  // 'f' or 'g'
  int row = 0;
  int col = 0;
  double lo = 0.0;
  double hi = 0.0;
};

// A state box restricts every claim to trajectories that stay inside it.
struct StateBox {
  Eigen::VectorXd lo;
  Eigen::VectorXd hi;
};

struct DesignSettings {
  Eigen::MatrixXd Q, R, S;
  Eigen::VectorXd x0, xhat0;
  double maxGainK = 0.0;  // bound on ||K||_2 (spectral norm)
  double maxGainL = 0.0;  // bound on ||L||_2
  double decayRate = 0.0;   // mu: V decreases at least like exp(-2 mu t)
  double strictness = 0.0;  // eps of "<= -eps I" imposed on the solver
  double verifyMargin = 0.0;  // relative margin the exact check must prove to certify
  // > 0: the observer is designed with the noise scenarios' perturbation (y, and f, times
  // 1 + a s, |s| <= 1) in its polytope at this amplitude (docs/sampled-data.md).
  double noiseAmplitude = 0.0;
  std::string scaling = "auto";  // auto | on | off
  std::string relaxation = "auto";  // auto | vertices | d-scaling
  // Which loop steps 1 and 2 design for: "continuous" (the ODE), or "sampled" (the
  // firmware's Euler loop at firmware.rate_hz, sampled/discrete_design.hpp).
  std::string loop = "continuous";
};

struct FirmwareSettings {
  double rateHz = 1000.0;
  std::string integrator = "euler";  // euler | rk4
  std::string arithmetic = "float";  // float | fixed: which step the firmware runs
  long baud = 1000000;
  int decimation = 10;
  std::string scenario = "clean";  // clean | sine140 | sine240 | sweep
  std::vector<PwmChannel> pwm;
};

// The emulated plant's own model where it is not the design model ([plant.true]): the
// plant step of the firmware and of the host reference integrates it, while the observer,
// the controller and every certificate keep the design's A, f and parameters. B and g are
// the design's: the actuator and the sensor are not modelled apart.
struct TruePlant {
  Eigen::MatrixXd A;
  std::map<std::string, double> parameters;
  std::vector<symbolic::Expression> f;  // plant.f with these parameters
};

struct Spec {
  std::string path;     // as given, for messages
  std::string sha256;   // of the file bytes and any parameter overrides
  std::string name;
  std::map<std::string, double> parameters;
  std::vector<std::string> stateNames, inputNames, outputNames;
  Eigen::MatrixXd A, B;
  std::vector<std::string> fText, gText;
  std::vector<symbolic::Expression> f;  // over x1..xn, u1..um
  std::vector<symbolic::Expression> g;
  std::vector<JacobianBound> userBounds;
  std::optional<StateBox> box;
  DesignSettings design;
  FirmwareSettings firmware;
  std::optional<TruePlant> truePlant;
  // Amplitudes that replace the noise table's, by scenario name (a campaign's draw; no
  // spec key sets them): the generated header carries them as it carries the table's.
  std::map<std::string, double> noiseAmplitudes;

  int n() const { return static_cast<int>(A.rows()); }
  int m() const { return static_cast<int>(B.cols()); }
  int p() const { return static_cast<int>(g.size()); }
};

// The spec as its plant sees it: A, f and the parameters of [plant.true] when there is
// one, else the spec itself.
Spec plantModel(const Spec& spec);

// Reads and checks a spec. Parameter overrides replace values of [parameters] (used by
// sweeps) and enter the hash. Throws InputError.
Spec loadSpec(const std::string& path, const std::map<std::string, double>& overrides = {});
// The file's bytes, within the spec size limit; throws InputError.
std::string readSpecText(const std::string& path);
Spec parseSpec(const std::string& text, const std::string& path,
               const std::map<std::string, double>& overrides = {});

}  // namespace obsctl
