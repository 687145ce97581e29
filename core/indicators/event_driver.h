// The event driver of an indicator run: the one place that knows a run's
// event grid — the steps, a renormalisation every τ and at the end of the
// transient, an RQA sample every Δs, and the end T — and walks it, as
// odeint's integrate_times walks its times and calls an observer. What runs
// between the events, and what happens at each, is the lane's: the scalar
// engine (core/indicators/indicators.cc, any integrator) and the batch's SIMD lanes
// (core/orbit_lanes.h's LaneRun, per instruction-set level) are both driven
// by the functions below, so that they walk the very same events.
//
// A lane models
//   void Advance(long n, long next);    // fixed grid: integrate steps n → next
//   void AdvanceTo(double t, double next);  // adaptive grid: integrate t → next
//   bool Event(const GridEvent& e);     // at each event; false stops the run
//
//   struct EventCount {  // a lane that integrates nothing and counts the events
//     int events = 0;
//     void Advance(long, long) {}
//     bool Event(const atlas::GridEvent&) { return ++events > 0; }
//   } lane;
//   atlas::EventGrid grid{.steps = 100, .renormalize_every = 10, .sample_every = 5};
//   atlas::DriveFixed(grid, 0.01, lane);  // events at n = 5, 10, 15, …, 100
//
// Kept free of Eigen, so that the batch's per-level translation units may include it.
#ifndef ATLAS_CORE_EVENT_DRIVER_H_
#define ATLAS_CORE_EVENT_DRIVER_H_

#include <algorithm>
#include <cmath>

namespace atlas {

// One event of a run: where it is, and what falls on it.
struct GridEvent {
  long n = 0;           // the step (fixed grid), or −1 (adaptive)
  double t = 0;         // its time
  bool sample = false;  // an RQA sample falls here
  // The tangents are renormalised here (never at T, where the indicators'
  // Finish takes the last growth).
  bool renormalize = false;
};

// A fixed-step run's events in whole steps of h = T/N: the orbit, and so
// every indicator, is the same bits whichever others are selected.
struct EventGrid {
  long steps = 0;  // N = ⌈T/dt⌉
  long renormalize_every = 1;
  long transient_step = 0;  // 0: no transient
  long sample_every = 1;

  // The first event after step n: a renormalisation, the end of the
  // transient, a sample, or N.
  long Next(long n) const {
    long next = std::min(steps, (n / renormalize_every + 1) * renormalize_every);
    next = std::min(next, (n / sample_every + 1) * sample_every);
    if (transient_step > n) next = std::min(next, transient_step);
    return next;
  }
  GridEvent At(long n, double h) const {
    const bool renormalize = n % renormalize_every == 0 || n == transient_step;
    return {n, static_cast<double>(n) * h, n % sample_every == 0, renormalize && n < steps};
  }
};

// Walks a fixed grid once: from event to event, the lane's Advance, then its
// Event (the sample at t = 0 is the lane's own, before the walk).
template <typename Lane>
void DriveFixed(const EventGrid& grid, double h, Lane& lane) {
  long n = 0;
  while (n < grid.steps) {
    const long next = grid.Next(n);
    lane.Advance(n, next);
    n = next;
    if (!lane.Event(grid.At(n, h))) return;
  }
}

// An adaptive run's events in time: multiples of τ and of Δs, the end of the
// transient, and T; the integrator lands on each.
struct AdaptiveGrid {
  double end = 0;         // T
  double tau = 1;         // τ
  double transient = 0;   // 0: none
  long sample_count = 0;  // samples at 0, Δs, …, the one at 0 the lane's
  double sample_interval = 0;

  // Times of events agree within this much (t = n·τ against sums of spans).
  static double Slack(double t) { return 1e-9 * std::max(1.0, std::abs(t)); }
};

// Walks an adaptive grid once, as DriveFixed a fixed one.
template <typename Lane>
void DriveAdaptive(const AdaptiveGrid& grid, Lane& lane) {
  double t = 0.0;
  long next_renormalization = 1;  // at next_renormalization · τ
  long samples = 1;               // the one at t = 0
  bool transient_pending = grid.transient > 0;
  while (grid.end - t > AdaptiveGrid::Slack(grid.end)) {
    double next = std::min(grid.end, static_cast<double>(next_renormalization) * grid.tau);
    if (transient_pending) next = std::min(next, grid.transient);
    if (samples < grid.sample_count) {
      next = std::min(next, static_cast<double>(samples) * grid.sample_interval);
    }
    lane.AdvanceTo(t, next);
    t = next;  // the event's own time, free of summed rounding
    const double slack = AdaptiveGrid::Slack(t);
    GridEvent event{-1, t, false, false};
    if (samples < grid.sample_count &&
        static_cast<double>(samples) * grid.sample_interval <= t + slack) {
      event.sample = true;
      ++samples;
    }
    if (static_cast<double>(next_renormalization) * grid.tau <= t + slack) {
      event.renormalize = true;
      ++next_renormalization;
    }
    if (transient_pending && grid.transient <= t + slack) {
      event.renormalize = true;
      transient_pending = false;
    }
    event.renormalize = event.renormalize && grid.end - t > slack;
    if (!lane.Event(event)) return;
  }
}

}  // namespace atlas

#endif  // ATLAS_CORE_EVENT_DRIVER_H_
