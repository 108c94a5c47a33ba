#pragma once

namespace digihead {

/// Makes OpenCV run each call on the calling thread; call once at the start
/// of a program, beside tuneAllocatorForImages().
///
/// Core parallelises over frames (one frame per worker). OpenCV's own
/// parallel_for_ (Debian builds it on TBB) would split each worker's
/// optical flow, colour conversion and filtering again into tasks of a
/// separate arena, so the cores spent their time handing tiny tasks back and
/// forth and spinning: on 2 cores `detect --workers 1` kept 1.3 cores busy
/// for the work of one, and `annotate` ran at 466 frames/s instead of 673.
/// Results do not change (every OpenCV kernel used is deterministic in its
/// thread count; tested by the bit-identical detection tests).
void keepOpenCvOnCallingThread();

}  // namespace digihead
