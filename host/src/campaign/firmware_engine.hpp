// The simavr backend: each run on the firmware itself (firmware/, Makefile.avr CAMPAIGN=1)
// under simavr, in this process. A run's plant is compiled in: the header carries the
// run's mismatched plant as its [plant.true], and one build serves every run with that
// plant (cached in BUILDS/<hash of the header>/, BUILDS the results folder's firmware/ or --builds, where make also notices changed
// firmware sources). Its start and noise amplitude are written into the firmware's start
// tables through the simulator before RESET (firmware/obsctl_start.h), so they cost no
// build. The observer, the controller, their arithmetic and the fixed-point formats are the
// design's (sized from the design's double reference, as the design firmware's are).
#pragma once

#include <Eigen/Dense>
#include <map>
#include <string>
#include <vector>

#include "campaign/engine.hpp"

namespace obsctl::campaign {

class FirmwareEngine : public Backend {
 public:
  // Loads the spec and gains; sizes the fixed-point formats when the spec's arithmetic is
  // fixed (a host compile). The firmware source folder (Makefile.avr, firmware/, common/,
  // boards/) is $OBSCTL_SOURCE_DIR, else the one obsctl was built from. Throws InputError.
  FirmwareEngine(const Campaign& campaign, const std::string& compiler, const std::string& builds);

  const Spec& spec() const override { return spec_; }
  RunInputs draw(long index) const override { return drawRun(campaign_, spec_, index); }
  // Throws std::runtime_error when the firmware does not run cleanly (no reply, a crash,
  // a corrupt frame or a gap in the samples): a record is never made of a partial run.
  Record run(const RunInputs& in, trajectory::Trajectory* trajectory = nullptr) const override;

  // Firmware builds this process made and ones it found already built.
  int builds() const { return builtCount_; }
  int reused() const { return reused_; }

 private:
  // The ELF for this plant (built when missing or out of date), and its firmware.json's path.
  std::pair<std::string, std::string> firmwareFor(const Spec& plant) const;

  Campaign campaign_;
  Spec spec_;
  Eigen::MatrixXd K_, L_, M_;
  Eigen::VectorXd peaks_;  // of the fixed-point formats; empty for the float step
  std::string buildsDir_, source_;
  mutable std::map<std::string, std::pair<std::string, std::string>> built_;  // header hash -> ELF, firmware.json
  mutable int builtCount_ = 0, reused_ = 0;
};

}  // namespace obsctl::campaign
