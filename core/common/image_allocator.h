#pragma once

namespace digihead {

/// Tunes the C allocator for image work; call once at the start of a program.
///
/// glibc serves blocks over 128 KiB straight from mmap and returns them with
/// munmap; every frame's pyramids, corner maps and decode buffers are that
/// size, so each frame pair paid for fresh zeroed pages — page faults were the
/// top of the profile and movement detection ran 2.5x slower. Keeping such
/// blocks on the heap (and the heap from shrinking) reuses them instead. The
/// cost is memory that stays reserved: tens of MiB, flat in drive length.
void tuneAllocatorForImages();

/// Returns freed heap memory to the system (glibc's malloc_trim; a no-op
/// elsewhere): for after a large load whose temporaries are gone, since the
/// tuning above keeps freed memory by default.
void releaseFreedMemory();

}  // namespace digihead
