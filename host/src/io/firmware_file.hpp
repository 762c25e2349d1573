// firmware.json: what a firmware build is, for every tool. codegen writes it beside the
// generated header from the same FirmwareBuild (codegen/firmware_build.hpp); the header
// is for the C compiler and nothing reads it back. Schema: docs/architecture.md, "The
// FirmwareBuild contract".
#pragma once

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "spec/spec.hpp"

namespace obsctl::io {

// The number a value the firmware computes is in: a float, or a fixed-point int32 raw
// with value = raw 2^-frac.
struct NumberFormat {
  bool fixed = false;
  int frac = 0;
  double value(std::int32_t raw) const;
};

// One signal of the SAMPLE stream, in its order: x1..xn, xhat1..xhatn, u1..um, y1..yp.
struct StreamedSignal {
  std::string name;  // "x1", "xhat3", "u1", "y2"
  NumberFormat format;
};

// One noise scenario as the firmware applies it (spec/noise_scenarios.hpp's table at
// this build's rate and amplitudes).
struct FirmwareScenario {
  std::string name;  // OBSCTL_SCENARIO_NAMES
  int index = 0;     // OBSCTL_SCENARIO_*, SET_SCENARIO's argument
  double amplitude = 0.0;
  bool onF = false;
  double f0 = 0.0, f1 = 0.0, sweepSeconds = 0.0;
  std::string applied;  // "sine140 10% at 140 Hz on y: applied at 140 Hz"
};

struct FirmwareTruePlant {
  std::vector<std::vector<double>> A;
  std::map<std::string, double> parameters;
};

struct FirmwareFile {
  std::string path;  // where it was read from, for messages (empty when built in memory)
  std::string generator;  // obsctl's version
  std::string specName, specSha256;
  std::string headerSha256;  // of the obsctl_gains.h written with it
  int n = 0, m = 0, p = 0;
  double rateHz = 0.0;
  std::string integrator, arithmetic;  // as the spec spells them (firmware.*)
  bool fixedAvailable = false;         // the header carries the fixed-point step
  long baud = 0;
  int decimation = 0;
  std::string scenario;  // the one the firmware starts in
  std::vector<FirmwareScenario> scenarios;
  std::vector<PwmChannel> pwm;
  std::vector<double> x0, xhat0;  // as the float step starts (float-rounded)
  std::vector<StreamedSignal> signals;
  std::optional<FirmwareTruePlant> truePlant;
  std::vector<std::string> caveats;

  // The streamed signal named so; throws std::out_of_range when there is none.
  const StreamedSignal& signal(const std::string& name) const;
};

std::string firmwareJson(const FirmwareFile& f);

// Throws InputError naming the file and the field when it is not a firmware.json this
// obsctl reads.
FirmwareFile readFirmwareFile(const std::string& path);

// gen/firmware.json next to an ELF (Makefile.avr's layout), if it exists.
std::optional<std::string> firmwareFileBesideElf(const std::string& elfPath);

}  // namespace obsctl::io
