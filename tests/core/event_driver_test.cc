#include "core/event_driver.h"

#include <gtest/gtest.h>

#include <vector>

namespace atlas {
namespace {

// Records what the driver asks of a lane.
struct RecordingLane {
  struct Call {
    double from, to;  // steps (fixed grid) or times (adaptive)
    GridEvent event;
  };
  std::vector<Call> calls;
  double from = 0, to = 0;
  int stop_after = -1;  // Event returns false at this call (−1: never)

  void Advance(long n, long next) {
    from = static_cast<double>(n);
    to = static_cast<double>(next);
  }
  void AdvanceTo(double t, double next) {
    from = t;
    to = next;
  }
  bool Event(const GridEvent& e) {
    calls.push_back({from, to, e});
    return static_cast<int>(calls.size()) != stop_after;
  }
};

// An event the driver should hand over: where the span ended (step or time),
// its time, and what falls on it.
struct Expected {
  double at, t;
  bool sample, renormalize;
};

// The lane saw exactly these events, each span running from the previous
// event to this one.
void ExpectEvents(const RecordingLane& lane, const std::vector<Expected>& expected) {
  ASSERT_EQ(lane.calls.size(), expected.size());
  double previous = 0;
  for (std::size_t k = 0; k < expected.size(); ++k) {
    const RecordingLane::Call& c = lane.calls[k];
    EXPECT_EQ(c.event.t, expected[k].t) << k;
    EXPECT_EQ(c.event.sample, expected[k].sample) << k;
    EXPECT_EQ(c.event.renormalize, expected[k].renormalize) << k;
    EXPECT_EQ(c.from, previous) << k;
    EXPECT_EQ(c.to, expected[k].at) << k;
    previous = expected[k].at;
  }
}

// N = 20 steps, a renormalisation every 6, the transient ending at step 4,
// a sample every 5. Counted by hand: the events are the union of {6, 12, 18},
// {4} and {5, 10, 15, 20} with 20 = N; none renormalises at N.
TEST(EventGrid, VisitsTheUnionOfTheEventsInOrderAndNeverRenormalisesAtTheEnd) {
  const EventGrid grid{.steps = 20, .renormalize_every = 6, .transient_step = 4, .sample_every = 5};
  RecordingLane lane;
  DriveFixed(grid, 0.5, lane);
  // t = n·h exactly (h = 0.5).
  ExpectEvents(lane, {{4, 2, false, true},
                      {5, 2.5, true, false},
                      {6, 3, false, true},
                      {10, 5, true, false},
                      {12, 6, false, true},
                      {15, 7.5, true, false},
                      {18, 9, false, true},
                      {20, 10, true, false}});
}

TEST(EventGrid, ALaneThatFailsStopsTheWalk) {
  const EventGrid grid{.steps = 10, .renormalize_every = 2, .sample_every = 10};
  RecordingLane lane;
  lane.stop_after = 3;  // the events at 2, 4, 6, then no more
  DriveFixed(grid, 1.0, lane);
  ASSERT_EQ(lane.calls.size(), 3u);
  EXPECT_EQ(lane.calls.back().event.n, 6);
}

// T = 1, τ = 0.3, the transient ending at 0.45, 3 samples Δs = 0.4 apart
// (at 0, 0.4, 0.8). By hand: 0.3 R, 0.4 S, 0.45 R, 0.6 R, 0.8 S, 0.9 R, 1 (T,
// no renormalisation); each event at its own time, not a sum of spans.
TEST(AdaptiveGrid, LandsOnEveryEventAtItsOwnTime) {
  const AdaptiveGrid grid{
      .end = 1.0, .tau = 0.3, .transient = 0.45, .sample_count = 3, .sample_interval = 0.4};
  RecordingLane lane;
  DriveAdaptive(grid, lane);
  ExpectEvents(lane, {{0.3, 0.3, false, true},
                      {0.4, 0.4, true, false},
                      {0.45, 0.45, false, true},
                      {2 * 0.3, 2 * 0.3, false, true},
                      {2 * 0.4, 2 * 0.4, true, false},
                      {3 * 0.3, 3 * 0.3, false, true},
                      {1.0, 1.0, false, false}});
}

}  // namespace
}  // namespace atlas
