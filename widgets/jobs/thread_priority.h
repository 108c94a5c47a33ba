#pragma once

namespace digihead {

/// Makes the calling thread yield to the GUI thread when the cores are busy:
/// on Linux a thread has its own nice value, raised here by `steps` (once per
/// thread; QThread priorities do nothing under SCHED_OTHER). Elsewhere a no-op.
/// Background work (jobs +5, point vectors and grid thumbnails +2) calls it;
/// the frame decoder and the auto layer, which serve the interaction, go +1:
/// ahead of those, behind the GUI thread.
void lowerThisThreadsPriority(int steps = 5);

}  // namespace digihead
