// Runs a campaign's runs on the host: the firmware's loop (common/loop) compiled once for
// the design's header in the campaign's arithmetic, with the plant step replaced by an
// Euler step in double of a model set per run (driver/obsctl_campaign_driver.c), so a run
// costs its steps, not a compile.
#pragma once

#include <Eigen/Dense>
#include <memory>
#include <string>

#include "campaign/campaign_file.hpp"
#include "campaign/draw.hpp"
#include "campaign/record.hpp"
#include "spec/spec.hpp"
#include "trajectory/trajectory.hpp"

namespace obsctl::reference {
class DiscreteReference;
}

namespace obsctl::campaign {

// What runs a campaign's runs: the host loop (Engine, below) or the firmware under simavr
// (firmware_engine.hpp).
class Backend {
 public:
  virtual ~Backend() = default;
  virtual const Spec& spec() const = 0;
  virtual RunInputs draw(long index) const = 0;
  // One run; with trajectory, every step of it as well.
  virtual Record run(const RunInputs& in, trajectory::Trajectory* trajectory = nullptr) const = 0;
};

// The campaign's backend; builds is the folder the simavr backend keeps its firmware builds in.
std::unique_ptr<Backend> makeBackend(const Campaign& campaign, const std::string& compiler, const std::string& builds);

// The plant of run in: the spec's (its [plant.true] when it has one) with the run's
// mismatches applied to its parameters and A.
Spec runPlant(const Spec& spec, const Campaign& campaign, const RunInputs& in);

class Engine : public Backend {
 public:
  // Loads the spec and gains, compiles the loop. Throws InputError (spec, gains) and
  // reference::CompileError.
  explicit Engine(const Campaign& campaign, const std::string& compiler = {});
  ~Engine() override;
  Engine(const Engine&) = delete;
  Engine& operator=(const Engine&) = delete;

  const Spec& spec() const override { return spec_; }
  RunInputs draw(long index) const override { return drawRun(campaign_, spec_, index); }
  Record run(const RunInputs& in, trajectory::Trajectory* trajectory = nullptr) const override;

 private:
  Campaign campaign_;
  Spec spec_;
  Eigen::MatrixXd K_, L_, M_;
  std::vector<std::string> parameterNames_;
  std::unique_ptr<reference::DiscreteReference> loop_;
};

// The C source of f(x) with the spec's parameters read from p[] in parameterNames order,
// for the campaign driver (double, whatever the loop's arithmetic).
std::string plantSource(const Spec& spec, const std::vector<std::string>& parameterNames);

}  // namespace obsctl::campaign
