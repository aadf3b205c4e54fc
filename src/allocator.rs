//! The C allocator's settings for this process. glibc returns freed memory
//! above its trim threshold (128 KiB by default, adapting up to 32 MiB) to
//! the kernel, and serves large blocks with fresh `mmap`s; lavapipe frees
//! and re-allocates its large per-frame buffers, so every frame paid for
//! page faults and `munmap`s (10–24 % of a frame in the kernel). Raised
//! thresholds keep those blocks in the heap: orbiting the default scene
//! in the editor at 1280 × 800 on lavapipe went from 46 to 32–35 ms of
//! whole-process CPU per frame (medians of 5 sessions).
//!
//! glibc reads its tunables only at start-up, and setting them from
//! inside the process would take `unsafe` (`mallopt`), so the program
//! re-executes itself once with `GLIBC_TUNABLES` set.

/// The tunables: large blocks up to 32 MiB (glibc's largest allowed
/// threshold) come from the heap, and the heap keeps up to 256 MiB free at
/// its top instead of returning it.
pub const TUNABLES: &str = "glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=268435456";

/// The environment variable glibc reads them from.
pub const TUNABLES_VAR: &str = "GLIBC_TUNABLES";

/// On Linux with glibc, when `GLIBC_TUNABLES` is not set (by the user or
/// by an earlier start), replaces this process with the same program and
/// arguments and [`TUNABLES`] set; returns only when it does not (another
/// platform, tunables already chosen, or the exec failed: then the program
/// simply runs with glibc's defaults).
pub fn reexec_with_tunables() {
    #[cfg(all(target_os = "linux", target_env = "gnu"))]
    {
        use std::os::unix::process::CommandExt;
        if std::env::var_os(TUNABLES_VAR).is_some() {
            return;
        }
        let Ok(program) = std::env::current_exe() else { return };
        let mut args = std::env::args_os();
        let arg0 = args.next().unwrap_or_else(|| program.clone().into_os_string());
        // exec returns only on failure.
        let _ = std::process::Command::new(&program).arg0(arg0).args(args).env(TUNABLES_VAR, TUNABLES).exec();
    }
}
