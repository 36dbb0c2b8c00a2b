#pragma once
// Work done ahead that nothing waits for yet (tomorrow's almanac during tonight's simulation): the calling
// thread is given Linux's SCHED_IDLE policy, so that it runs when a core would otherwise idle (the decisions
// waiting for a snapshot, the snapshot worker between snapshots) rather than taking a core from the two
// threads the simulation's time is spent on (issue 29: at the normal priority, the 90 nights' decisions
// waited 0.27-0.30 s of 3.2 s for snapshots; at idle priority 0.23-0.25 s, the run 0.96 of the time with
// the two-ahead snapshots). Elsewhere, and if refused, nothing changes: a matter of speed, never of results.
#if defined(__linux__)
#include <sched.h>
#endif

namespace fbsched::util {

inline void run_at_idle_priority() {
#if defined(__linux__)
  sched_param p{};
  p.sched_priority = 0;
  (void)sched_setscheduler(0, SCHED_IDLE, &p);  // 0: this thread (Linux schedules threads by their ids)
#endif
}

}  // namespace fbsched::util
