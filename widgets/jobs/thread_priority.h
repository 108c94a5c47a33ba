#pragma once

namespace digihead {

/// Makes the calling thread yield to the GUI thread when the cores are busy:
/// on Linux a thread has its own nice value, raised here by `steps` (once per
/// thread; QThread priorities do nothing under SCHED_OTHER). Elsewhere a no-op.
/// Background work (jobs, point vectors, grid thumbnails) calls it; the frame
/// decoder does not (it serves the interaction).
void lowerThisThreadsPriority(int steps = 5);

}  // namespace digihead
