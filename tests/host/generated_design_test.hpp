// A fixture with the spec and gains the build generated build/generated/obsctl_gains.h
// from (OBSCTL_GENERATED_SPEC, OBSCTL_GENERATED_DIR), for the suites that compile the
// loop at run time against the same design as the in-tree loop.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "io/gains_file.hpp"
#include "spec/spec.hpp"

namespace obsctl::test {

class GeneratedDesignTest : public testing::Test {
 protected:
  void SetUp() override {
    spec_ = loadSpec(OBSCTL_GENERATED_SPEC);
    gains_ = io::readGains(std::string(OBSCTL_GENERATED_DIR) + "/gains.json", spec_.n(), spec_.m(), spec_.p());
  }
  Spec spec_;
  io::Gains gains_;
};

}  // namespace obsctl::test
