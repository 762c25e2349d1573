#include "hil/hil_loop.hpp"

namespace obsctl::hil {

namespace {

std::vector<float> toF32(const std::vector<double>& v) { return std::vector<float>(v.begin(), v.end()); }

trajectory::Sample row(std::uint32_t k, double rateHz, const std::vector<double>& x, const std::vector<double>& xhat,
                       const std::vector<double>& u, const std::vector<float>& y) {
  trajectory::Sample s;
  s.seq = k;
  s.step = k;
  s.t = k / rateHz;
  // Constructed, not copy-assigned: GCC 12 warns falsely (-Wnonnull) on vector copy-assignment.
  s.x = std::vector<double>(x.begin(), x.end());
  s.xhat = std::vector<double>(xhat.begin(), xhat.end());
  s.u = std::vector<double>(u.begin(), u.end());
  s.y = std::vector<double>(y.begin(), y.end());
  return s;
}

// Hands the sink the rows that are final: all but the last, whose cycles the next reply brings.
class SinkFeed {
 public:
  SinkFeed(log::SampleSink* sink, const HilRun& run, double rateHz, HostClock* clock)
      : sink_(sink), run_(run), clock_(clock) {
    if (sink_) sink_->onLayout(run.trajectory.n, run.trajectory.m, run.trajectory.p, rateHz);
  }
  void upTo(std::size_t end) {
    if (!sink_) return;
    for (; sent_ < end; ++sent_) sink_->onSample(run_.trajectory.samples[sent_]);
    link::LinkCounters c;
    c.frames = c.samples = sent_;
    c.overruns = run_.counts.chipMissed;
    c.drops = run_.counts.lostU;
    sink_->onCounters(c, clock_ != nullptr ? clock_->seconds() : 0.0);
  }
  void beforeLast() { upTo(run_.trajectory.samples.empty() ? 0 : run_.trajectory.samples.size() - 1); }

 private:
  log::SampleSink* sink_;
  const HilRun& run_;
  HostClock* clock_;
  std::size_t sent_ = 0;
};

}  // namespace

HilRun runHil(reference::PlantHalf& plant, Chip& chip, int n, int m, int p, std::uint32_t steps, double rateHz,
              HostClock* clock, log::SampleSink* sink) {
  HilRun run;
  run.trajectory.n = n;
  run.trajectory.m = m;
  run.trajectory.p = p;
  run.trajectory.samples.reserve(steps);
  run.timing.reserve(steps);
  SinkFeed feed(sink, run, rateHz, clock);
  const auto now = [&] { return clock != nullptr ? clock->seconds() : 0.0; };

  std::vector<double> uHeld(static_cast<std::size_t>(m), 0.0);
  std::vector<double> x, xhatLast(static_cast<std::size_t>(n), 0.0);
  std::vector<float> y = toF32(plant.measure(uHeld, &x));
  double turnaround = 0.0;
  chip.sendY(0, y);

  std::uint32_t k = 0;
  while (k < steps) {
    ChipReply r = chip.awaitU(k);
    const double received = now();
    if (r.step < k) continue;  // a reply for a step already closed (cannot happen in order; ignored)
    // Replies that never came: the plant ran those periods with the last u held.
    while (k < r.step && k < steps) {
      run.trajectory.samples.push_back(row(k, rateHz, x, xhatLast, uHeld, y));
      StepTiming t;
      t.step = k;
      t.lost = true;
      run.timing.push_back(t);
      ++run.counts.lostU;
      plant.step(uHeld);
      y = toF32(plant.measure(uHeld, &x));
      ++k;
    }
    if (k >= steps) break;
    run.counts.hostLate = r.hostLate;
    run.counts.chipMissed = r.chipMissed;
    if (!run.timing.empty()) run.timing.back().chipCycles = r.cycles;  // HIL_U k carries step k-1's cycles
    if (!run.trajectory.samples.empty()) run.trajectory.samples.back().cycles = r.cycles;

    trajectory::Sample s = row(k, rateHz, x, r.xhat, r.u, y);
    s.overruns = run.counts.chipMissed;
    s.dropped = run.counts.lostU;
    run.trajectory.samples.push_back(std::move(s));
    feed.beforeLast();
    StepTiming t;
    t.step = k;
    t.fresh = r.fresh;
    t.yStep = r.yStep;
    t.roundTripUs = r.roundTripUs;
    t.hostTurnaroundUs = turnaround * 1e6;
    t.uAfterYUs = r.uAfterYUs;
    t.chipMissed = run.counts.chipMissed;
    t.hostLate = run.counts.hostLate;
    run.timing.push_back(t);
    xhatLast = std::move(r.xhat);
    uHeld = std::move(r.u);

    plant.step(uHeld);
    y = toF32(plant.measure(uHeld, &x));
    const double sent = now();
    turnaround = sent - received;
    ++k;
    if (k < steps) chip.sendY(k, y);
  }
  run.counts.steps = static_cast<std::uint32_t>(run.trajectory.samples.size());
  feed.upTo(run.trajectory.samples.size());
  return run;
}

}  // namespace obsctl::hil
