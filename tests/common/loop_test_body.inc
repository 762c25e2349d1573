// Shared by loop_float_test.cpp and loop_double_test.cpp, which define LOOP_SUITE, TOL_X
// (one step, state) and TOL_Y (one step, outputs: the float build uses the table sin,
// and the noise phase is a u32 within ~1e-6 turn of the nominal one)
// before including obsctl_loop.h in their own precision.
//
// The reference is the robot written out by hand from the spec (f4 = gamma sin x3,
// g = [x1, sin 2 x2]) with the header's dense matrices, a plain Euler step in long
// double: independent of the generated hot path and of the noise code.

namespace {

using Real = obsctl_real;
constexpr int N = OBSCTL_N, M = OBSCTL_M, P = OBSCTL_P;
const float A[N][N] = OBSCTL_A_INIT;
const float B[N][M] = OBSCTL_B_INIT;
const float K[M][N] = OBSCTL_K_INIT;
const float L[N][P] = OBSCTL_L_INIT;
const float X0[N] = OBSCTL_X0_INIT;
const float XHAT0[N] = OBSCTL_XHAT0_INIT;
constexpr long double kDt = 1.0L / 1000.0L;
constexpr long double kGamma = 3.33L;

struct Ref {
  long double x[N], xhat[N], u, y[P];
};

// Step k of the robot; noise factor ny on y and nf on f, as docs/method.md, The sampled loop and noise.
Ref refStep(const long double x[N], const long double xhat[N], long double ny, long double nf) {
  Ref r{};
  r.u = 0;
  for (int j = 0; j < N; ++j) r.u -= K[0][j] * xhat[j];
  r.y[0] = x[0] * ny;
  r.y[1] = std::sin(2.0L * x[1]) * ny;
  const long double e[P] = {r.y[0] - xhat[0], r.y[1] - std::sin(2.0L * xhat[1])};
  for (int i = 0; i < N; ++i) {
    long double dx = B[i][0] * r.u, dxh = B[i][0] * r.u;
    for (int j = 0; j < N; ++j) {
      dx += A[i][j] * x[j];
      dxh += A[i][j] * xhat[j];
    }
    if (i == 3) {
      dx += nf * kGamma * std::sin(x[2]);
      dxh += kGamma * std::sin(xhat[2]);
    }
    for (int j = 0; j < P; ++j) dxh += L[i][j] * e[j];
    r.x[i] = x[i] + kDt * dx;
    r.xhat[i] = xhat[i] + kDt * dxh;
  }
  return r;
}

TEST(LOOP_SUITE, RunsOnTheRobotHeader) {
  EXPECT_STREQ(OBSCTL_SPEC_NAME, "flexible_joint");
  EXPECT_EQ(OBSCTL_INTEGRATOR, OBSCTL_INTEGRATOR_EULER);
  EXPECT_EQ(OBSCTL_RATE_HZ, 1000UL);
}

TEST(LOOP_SUITE, FirstStepMatchesAHandWrittenEulerStep) {
  obsctl_loop_t loop;
  obsctl_loop_init(&loop);
  ASSERT_EQ(obsctl_loop_set_scenario(&loop, OBSCTL_SCENARIO_CLEAN), 0);
  obsctl_loop_reset(&loop);
  long double x[N], xh[N];
  for (int i = 0; i < N; ++i) {
    x[i] = X0[i];
    xh[i] = XHAT0[i];
  }
  const obsctl_loop_record_t* r = obsctl_loop_step(&loop);
  const Ref ref = refStep(x, xh, 1.0L, 1.0L);
  EXPECT_EQ(r->step, 0u);
  for (int i = 0; i < N; ++i) {
    EXPECT_EQ(r->x[i], X0[i]);
    EXPECT_EQ(r->xhat[i], XHAT0[i]);
  }
  EXPECT_NEAR(r->u[0], static_cast<double>(ref.u), TOL_X);
  for (int j = 0; j < P; ++j) EXPECT_NEAR(r->y[j], static_cast<double>(ref.y[j]), TOL_Y) << j;
  const obsctl_loop_record_t* next = obsctl_loop_state(&loop);
  EXPECT_EQ(next->step, 1u);
  for (int i = 0; i < N; ++i) {
    EXPECT_NEAR(next->x[i], static_cast<double>(ref.x[i]), TOL_X) << i;
    EXPECT_NEAR(next->xhat[i], static_cast<double>(ref.xhat[i]), TOL_X) << i;
  }
}

// Each step against the reference started from the loop's own state: the per-step
// error stays at the one-step tolerance for a whole noisy run.
void checkEveryStep(uint8_t scenario, long double a, bool onF, long double f0, long double f1, int steps) {
  obsctl_loop_t loop;
  obsctl_loop_init(&loop);
  ASSERT_EQ(obsctl_loop_set_scenario(&loop, scenario), 0);
  obsctl_loop_reset(&loop);
  long double phase = 0.0L;  // turns, integrated in long double from the nominal frequency
  for (int k = 0; k < steps; ++k) {
    long double x[N], xh[N];
    const obsctl_loop_record_t* before = obsctl_loop_state(&loop);
    for (int i = 0; i < N; ++i) {
      x[i] = before->x[i];
      xh[i] = before->xhat[i];
    }
    const long double s = a == 0 ? 0.0L : std::sin(2.0L * M_PI * phase);
    const long double ny = 1.0L + a * s;
    const Ref ref = refStep(x, xh, ny, onF ? ny : 1.0L);
    const obsctl_loop_record_t* r = obsctl_loop_step(&loop);
    ASSERT_EQ(r->step, static_cast<uint32_t>(k));
    for (int j = 0; j < P; ++j) ASSERT_NEAR(r->y[j], static_cast<double>(ref.y[j]), TOL_Y) << "k=" << k << " y" << j;
    const obsctl_loop_record_t* next = obsctl_loop_state(&loop);
    for (int i = 0; i < N; ++i) {
      ASSERT_NEAR(next->x[i], static_cast<double>(ref.x[i]), TOL_X) << "k=" << k << " x" << i;
      ASSERT_NEAR(next->xhat[i], static_cast<double>(ref.xhat[i]), TOL_X + 2 * TOL_Y * L[i][1] * kDt) << "k=" << k;
    }
    const long double f = f0 + (f1 - f0) * static_cast<long double>(k % 10000) / 10000.0L;
    phase += f * kDt;
    phase -= std::floor(phase);
  }
}

TEST(LOOP_SUITE, CleanRunMatchesTheReferenceStepByStep) { checkEveryStep(OBSCTL_SCENARIO_CLEAN, 0, false, 0, 0, 3000); }
TEST(LOOP_SUITE, Sine140OnYOnly) { checkEveryStep(OBSCTL_SCENARIO_SINE140, 0.10L, false, 140, 140, 3000); }
TEST(LOOP_SUITE, Sine240OnYAndF) { checkEveryStep(OBSCTL_SCENARIO_SINE240, 0.30L, true, 240, 240, 3000); }
// The sweep's frequency (550 -> 3800 Hz over 10 s) is integrated from its nominal value:
// at a 1 kHz step every frequency above 500 Hz aliases, and the reference, sampled at
// the same instants, sees exactly the same samples; the loop's u32 phase agrees to
// about 1e-6 turn after 12000 steps (through the restart at step 10000).
TEST(LOOP_SUITE, SweepOnYAndFThroughItsRestart) { checkEveryStep(OBSCTL_SCENARIO_SWEEP, 0.45L, true, 550, 3800, 12000); }

TEST(LOOP_SUITE, SweepAliasesAsSampled) {
  // At step k the phase advances by f_k / rate turns; what the loop applies is that
  // modulo one turn: 550 Hz -> 450 Hz (as -450), 3800 Hz -> 200 Hz (as -200 mirrored: 800).
  obsctl_noise_t nz;
  obsctl_noise_start(&nz, OBSCTL_SCENARIO_SWEEP);
  EXPECT_NEAR(nz.inc / 4294967296.0, 0.55, 1e-9);
  for (int k = 0; k < 9999; ++k) obsctl_noise_advance(&nz);
  const double applied = nz.inc / 4294967296.0 * 1000.0;  // in [0, 1000) Hz
  EXPECT_NEAR(applied, 800.0, 0.5) << "3800 Hz at 1 kHz: the chip applies 800 Hz, i.e. a 200 Hz alias";
  obsctl_noise_advance(&nz);
  EXPECT_NEAR(nz.inc / 4294967296.0, 0.55, 1e-9) << "restarts at 550 Hz after 10 s";
}

TEST(LOOP_SUITE, ResetAndScenarioChange) {
  obsctl_loop_t loop;
  obsctl_loop_init(&loop);
  EXPECT_EQ(loop.noise.scenario, OBSCTL_SCENARIO);
  for (int k = 0; k < 10; ++k) obsctl_loop_step(&loop);
  EXPECT_EQ(obsctl_loop_set_scenario(&loop, OBSCTL_SCENARIO_COUNT), 1);
  EXPECT_EQ(loop.noise.scenario, OBSCTL_SCENARIO) << "a bad scenario changes nothing";
  EXPECT_EQ(obsctl_loop_set_scenario(&loop, OBSCTL_SCENARIO_SWEEP), 0);
  EXPECT_EQ(obsctl_loop_state(&loop)->step, 10u) << "a scenario change keeps the state";
  obsctl_loop_reset(&loop);
  EXPECT_EQ(loop.noise.scenario, OBSCTL_SCENARIO_SWEEP) << "reset keeps the scenario";
  EXPECT_EQ(obsctl_loop_state(&loop)->step, 0u);
  for (int i = 0; i < N; ++i) {
    EXPECT_EQ(obsctl_loop_state(&loop)->x[i], X0[i]);
    EXPECT_EQ(obsctl_loop_state(&loop)->xhat[i], XHAT0[i]);
  }
}

// What the firmware does with a SAMPLE: hold the record a step returned while the loop
// runs on, then release it. The held record must stay as it was, a second hold must be
// refused, a reset must not touch it, and the loop's trajectory must not depend on it.
// Field by field: the double build's record has padding after `step`.
bool sameRecord(const obsctl_loop_record_t& a, const obsctl_loop_record_t& b) {
  return a.step == b.step && std::memcmp(a.x, b.x, sizeof a.x) == 0 && std::memcmp(a.xhat, b.xhat, sizeof a.xhat) == 0 &&
         std::memcmp(a.u, b.u, sizeof a.u) == 0 && std::memcmp(a.y, b.y, sizeof a.y) == 0;
}

TEST(LOOP_SUITE, HeldRecordStaysWhileTheLoopRunsOnAndChangesNothing) {
  obsctl_loop_t plain, holding;
  obsctl_loop_init(&plain);
  obsctl_loop_init(&holding);
  obsctl_loop_set_scenario(&plain, OBSCTL_SCENARIO_SINE240);
  obsctl_loop_set_scenario(&holding, OBSCTL_SCENARIO_SINE240);
  obsctl_loop_record_t copy{};
  obsctl_loop_record_t* held = nullptr;
  for (int k = 0; k < 200; ++k) {
    const obsctl_loop_record_t* a = obsctl_loop_step(&plain);
    const obsctl_loop_record_t* b = obsctl_loop_step(&holding);
    ASSERT_TRUE(sameRecord(*a, *b)) << "step " << k;
    if (k == 10 || k == 120) {
      held = obsctl_loop_hold(&holding);
      ASSERT_NE(held, nullptr) << "step " << k;
      EXPECT_EQ(held, b);
      copy = *held;
    } else if (k == 20) {
      EXPECT_EQ(obsctl_loop_hold(&holding), nullptr) << "one record at a time";
    } else if (k == 60) {
      obsctl_loop_release(&holding);
      held = nullptr;
    }
    if (held != nullptr) {
      ASSERT_TRUE(sameRecord(*held, copy)) << "held record written at step " << k;
    }
  }
  ASSERT_NE(held, nullptr);
  obsctl_loop_reset(&holding);
  EXPECT_TRUE(sameRecord(*held, copy)) << "a reset wrote the held record";
  EXPECT_EQ(obsctl_loop_state(&holding)->step, 0u);
  obsctl_loop_release(&holding);
  EXPECT_NE(obsctl_loop_hold(&holding), nullptr) << "released: it can be held again";
}

TEST(LOOP_SUITE, ObserverConvergesAndControlStabilises) {
  obsctl_loop_t loop;
  obsctl_loop_init(&loop);
  obsctl_loop_set_scenario(&loop, OBSCTL_SCENARIO_CLEAN);
  obsctl_loop_reset(&loop);
  for (int k = 0; k < 10000; ++k) obsctl_loop_step(&loop);
  const obsctl_loop_record_t* r = obsctl_loop_state(&loop);
  for (int i = 0; i < N; ++i) {
    EXPECT_LT(std::fabs(r->x[i]), 1e-3) << i;
    EXPECT_LT(std::fabs(r->x[i] - r->xhat[i]), 1e-3) << i;
  }
}

}  // namespace
