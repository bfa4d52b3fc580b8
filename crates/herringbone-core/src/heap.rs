//! Keep freed heap memory in the process for reuse (glibc on Linux).
//!
//! A 12-DOF simulation records its kept samples in ten channels (1.6 MB for
//! the bench case's 20 000 samples), and a sweep allocates and frees such a
//! record at every point. glibc's defaults give memory of that size back to the
//! kernel when it is freed (its trim threshold follows the largest block freed
//! so far, a few hundred kB), so every point first-touched its pages again: the
//! page faults took 0.6 ms per point of the bench sweep, 6 % of the scalar path
//! and 11 % of the SIMD batch (docs/performance.md, session 8). Raising the
//! mmap threshold to 32 MiB (the largest glibc takes; larger blocks, e.g. a
//! housing's FE matrices, still come from and go back to the kernel) and the
//! trim threshold to 256 MiB keeps the freed records for the next point. The
//! cost is that freed memory stays with the process until it exits: up to
//! 256 MiB at the top of each malloc arena (the main one and one per worker
//! thread), and freed blocks below a live one as always. That suits a
//! command-line run (a memory-limited Slurm shard with many workers may prefer
//! the defaults: `GLIBC_TUNABLES=glibc.malloc.trim_threshold=131072` restores
//! the trimming); the Python package does not call it (the
//! interpreter's allocator settings are the user's: `GLIBC_TUNABLES=
//! glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=268435456`
//! gives the same).

/// Set the thresholds above (a no-op off glibc). Call once at start, before
/// other threads allocate.
pub fn keep_freed_memory() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    // SAFETY: mallopt only sets two of glibc malloc's tuning parameters; it
    // touches no memory of ours, and a value it refuses leaves the default.
    unsafe {
        libc::mallopt(libc::M_MMAP_THRESHOLD, 32 << 20);
        libc::mallopt(libc::M_TRIM_THRESHOLD, 256 << 20);
    }
}
