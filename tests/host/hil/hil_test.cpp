// The host side of hardware in the loop: the loop's halves against the whole step, the HIL
// timing loop with a chip that loses a reply, and the timing CSV.
#include <gtest/gtest.h>

#include <unistd.h>

#include <filesystem>
#include <fstream>

#include "hil/hil_loop.hpp"
#include "hil/local_chip.hpp"
#include "hil/simulate_hil.hpp"
#include "hil/timing_csv.hpp"
#include "io/gains_file.hpp"
#include "codegen/host_reference.hpp"
#include "reference/discrete_reference.hpp"
#include "reference/hil_halves.hpp"
#include "spec/input_error.hpp"
#include "spec/spec.hpp"

#include "../generated_design_test.hpp"

namespace obsctl {
namespace {

using reference::ControllerHalf;
using reference::DiscreteReference;
using reference::PlantHalf;
using reference::Precision;

class HilHost : public test::GeneratedDesignTest {};

// Plant half then controller half, both in double, in the order of obsctl_loop_step:
// bit for bit the whole step (the robot's g does not depend on u, so y_k = g(x_k, u_k-1)
// is y_k = g(x_k, u_k)). So the cut changed nothing the HIL run relies on.
TEST_F(HilHost, HalvesComposeToTheWholeStepBitForBit) {
  const DiscreteReference ref = codegen::hostReference(spec_, gains_.K, gains_.L, Precision::Double);
  for (int scenario : {0, 2, 3}) {
    SCOPED_TRACE(scenario);
    const trajectory::Trajectory whole = ref.run(scenario, 1500, 1);
    PlantHalf plant(ref, scenario);
    ControllerHalf controller(ref);
    std::vector<double> u(static_cast<std::size_t>(spec_.m()), 0.0), x, xhat;
    for (std::uint32_t k = 0; k < 1500; ++k) {
      const std::vector<double> y = plant.measure(u, &x);
      u = controller.control(&xhat);
      const trajectory::Sample& s = whole.samples[k];
      ASSERT_EQ(x, s.x) << k;
      ASSERT_EQ(xhat, s.xhat) << k;
      ASSERT_EQ(u, s.u) << k;
      ASSERT_EQ(y, s.y) << k;
      plant.step(u);
      controller.observe(y);
    }
  }
}

// A replay that holds nothing is the plain --hil run; one that holds a y changes it.
TEST_F(HilHost, ReplayOfFreshYsIsThePlainRunAndAHeldYIsNot) {
  const hil::HilRun plain = hil::simulateHil(spec_, gains_.K, gains_.L, 0, 400);
  std::vector<std::uint32_t> identity(400);
  for (std::uint32_t k = 0; k < 400; ++k) identity[k] = k;
  const hil::HilRun same = hil::simulateHil(spec_, gains_.K, gains_.L, 0, 400, {}, identity);
  std::vector<std::uint32_t> held = identity;
  held[100] = 99;
  const hil::HilRun other = hil::simulateHil(spec_, gains_.K, gains_.L, 0, 400, {}, held);
  ASSERT_EQ(plain.trajectory.samples.size(), 400u);
  for (std::size_t k = 0; k < 400; ++k) {
    EXPECT_EQ(same.trajectory.samples[k].xhat, plain.trajectory.samples[k].xhat) << k;
    if (k <= 100) {
      EXPECT_EQ(other.trajectory.samples[k].xhat, plain.trajectory.samples[k].xhat) << k;
    }
  }
  EXPECT_NE(other.trajectory.samples[101].xhat, plain.trajectory.samples[101].xhat);
  EXPECT_EQ(other.timing[100].yStep, 99u);
  EXPECT_FALSE(other.timing[100].fresh);
  EXPECT_TRUE(plain.counts.clean());
}

// A chip whose reply for step 5 never comes: the plant runs step 5 with u_4 held, the row
// says so, and the run is not clean.
class LosingChip : public hil::Chip {
 public:
  explicit LosingChip(const DiscreteReference& ref) : inner_(ref) {}
  void sendY(std::uint32_t step, const std::vector<float>& y) override {
    inner_.sendY(step, y);
    if (step == 5) inner_.sendY(6, y);  // the chip holds y_5 at tick 6: no y_6 will come
  }
  hil::ChipReply awaitU(std::uint32_t step) override {
    hil::ChipReply r = inner_.awaitU(step);
    if (r.step == 5) r = inner_.awaitU(6);  // u_5 lost on the way
    return r;
  }

 private:
  hil::LocalChip inner_;
};

TEST_F(HilHost, ALostReplyHoldsUAndIsCounted) {
  const DiscreteReference plantLib = codegen::hostReference(spec_, gains_.K, gains_.L, Precision::Double);
  const DiscreteReference chipLib = codegen::hostReference(spec_, gains_.K, gains_.L, Precision::Float);
  PlantHalf plant(plantLib, 0);
  LosingChip chip(chipLib);
  const hil::HilRun run = hil::runHil(plant, chip, spec_.n(), spec_.m(), spec_.p(), 20, spec_.firmware.rateHz);
  ASSERT_EQ(run.trajectory.samples.size(), 20u);
  EXPECT_EQ(run.counts.lostU, 1u);
  EXPECT_FALSE(run.counts.clean());
  EXPECT_TRUE(run.timing[5].lost);
  EXPECT_EQ(run.trajectory.samples[5].u, run.trajectory.samples[4].u);
  EXPECT_EQ(run.trajectory.samples[6].dropped, 1u);
  for (std::uint32_t k = 0; k < 20; ++k) EXPECT_EQ(run.trajectory.samples[k].step, k);
}

TEST(HilTimingCsv, YStepsRoundTripAndBadFilesAreNamed) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("obsctl_hil_unit_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  std::vector<hil::StepTiming> t(4);
  for (std::uint32_t k = 0; k < 4; ++k) {
    t[k].step = k;
    t[k].yStep = k == 2 ? 1 : k;
    t[k].fresh = k != 2;
    t[k].roundTripUs = 1000.5;
  }
  const std::string path = (dir / "t.csv").string();
  hil::writeTimingCsv(path, t);
  EXPECT_EQ(hil::readYSteps(path), (std::vector<std::uint32_t>{0, 1, 1, 3}));
  const hil::Spread s = hil::roundTripSpread(t);
  EXPECT_EQ(s.count, 2u);  // steps 1 and 3: step 0 has no round trip, step 2 was not fresh
  std::ofstream(dir / "bad.csv") << "step,fresh,lost,y_step,round_trip_us\n0,1,0,0,\n1,1,0,2,\n";
  try {
    hil::readYSteps((dir / "bad.csv").string());
    ADD_FAILURE() << "accepted a y from the future";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("line 3"), std::string::npos) << e.what();
  }
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace obsctl
