// A firmware.json for a board that is not a real firmware build: the fake board of
// tests/host/log/fake_board.hpp, or a port that is never opened. A float build of
// n = m = p = 1 with the zero spec hash the fake board's PING reply carries.
#pragma once

#include <filesystem>
#include <fstream>
#include <string>

#include "io/firmware_file.hpp"
#include "run_command.hpp"

namespace obsctl::test {

inline std::string fakeFirmwareFile(const std::string& suite) {
  const std::filesystem::path path = scratchDir(suite, "fake_firmware") / "firmware.json";
  io::FirmwareFile f;
  f.generator = suite;
  f.specName = "fake_board";
  f.specSha256 = std::string(64, '0');
  f.headerSha256 = std::string(64, '0');
  f.n = f.m = f.p = 1;
  f.rateHz = 1000.0;
  f.integrator = "euler";
  f.arithmetic = "float";
  f.baud = 1000000;
  f.decimation = 1;
  f.scenario = "clean";
  f.x0 = f.xhat0 = {0.0};
  for (const char* name : {"x1", "xhat1", "u1", "y1"}) f.signals.push_back({name, {}});
  std::ofstream(path) << io::firmwareJson(f);
  return path.string();
}

}  // namespace obsctl::test
