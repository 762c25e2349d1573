// The firmware build as a value: (spec, gains) and, for the fixed-point step, the peaks its
// formats are sized from, turned into everything a firmware build is. Rendered twice from
// that one value: obsctl_gains.h for the C compiler (header_writer.hpp) and firmware.json
// for every tool (io/firmware_file.hpp). Nothing reads the header back.
#pragma once

#include <Eigen/Dense>
#include <optional>
#include <string>
#include <vector>

#include "io/firmware_file.hpp"
#include "spec/spec.hpp"

namespace obsctl::codegen {

struct FirmwareBuild {
  std::string header;         // obsctl_gains.h
  io::FirmwareFile firmware;  // firmware.json's contents
};

// peaks: as fixedPointSection takes them, or null for a build without the fixed step
// (then the spec's arithmetic must be "float"). Caveats go into the header's banner and
// firmware.json. Deterministic.
FirmwareBuild renderFirmwareBuild(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                  const Eigen::VectorXd* peaks, const std::vector<std::string>& caveats = {});

// The double reference's peaks over every scenario (reference::loopPeaks over
// reference::defaultPeakSteps), what the fixed-point formats are sized from. Throws
// reference::CompileError when the reference does not build.
Eigen::VectorXd fixedPointPeaks(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                                const std::string& compiler = {});

// The build the firmware gets for these gains: with the spec's arithmetic "fixed", the
// formats are sized from the double reference over every scenario (reference::loopPeaks
// over reference::defaultPeakSteps). compiler: as reference::compilerCommand takes it.
// Throws reference::CompileError when the reference does not build.
FirmwareBuild firmwareBuild(const Spec& spec, const Eigen::MatrixXd& K, const Eigen::MatrixXd& L,
                            const std::vector<std::string>& caveats = {}, const std::string& compiler = {});

}  // namespace obsctl::codegen
