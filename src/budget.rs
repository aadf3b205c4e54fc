//! The memory budget: every large allocation (meshes, render targets, the
//! reference's sample buffers, decoded mask images) asks [`check`] first, so
//! a scene or file too large for this machine is refused with numbers instead
//! of aborting the process.
//!
//! The limit is a quarter of physical memory, less where `ulimit -v` or a
//! cgroup's `memory.max` leaves less (see [`default_limit`]), unless `PHONGMIX_MEMORY_BUDGET`
//! (bytes, or with a K/M/G suffix: `6G`) or the command line's
//! `--memory-budget` says otherwise.

use std::sync::atomic::{AtomicU64, Ordering};

use thiserror::Error;

/// The environment variable that overrides the default limit.
pub const ENV_VAR: &str = "PHONGMIX_MEMORY_BUDGET";

/// Used when physical memory cannot be read: 4 GiB.
const FALLBACK_BYTES: u64 = 4 << 30;

/// 0: not decided yet.
static LIMIT: AtomicU64 = AtomicU64::new(0);

/// A refused allocation: what, how much it needs, and the limit — the
/// budget's, or the system's when the budget allowed it and the allocator
/// still refused (an address-space limit, a full machine).
#[derive(Clone, Debug, PartialEq, Eq, Error)]
#[error("{}", self.describe())]
pub struct BudgetError {
    /// What asked (e.g. "the f64 reference at 4096×4096, 64 samples per pixel").
    pub what: String,
    /// Bytes it needs.
    pub needed: u64,
    /// The budget in force.
    pub limit: u64,
    /// True when the budget allowed it and the system's allocator refused.
    pub refused_by_system: bool,
}

impl BudgetError {
    fn describe(&self) -> String {
        let (needed, limit) = (bytes_text(self.needed), bytes_text(self.limit));
        if self.refused_by_system {
            format!(
                "{} needs {needed} of memory, within phongmix's budget of {limit} but more than the system would give \
                 (close other programs, or lower the budget with {ENV_VAR} or --memory-budget so phongmix asks less)",
                self.what
            )
        } else {
            format!(
                "{} needs {needed} of memory, over phongmix's budget of {limit} (set {ENV_VAR}, e.g. {ENV_VAR}=16G, \
                 or --memory-budget to change it)",
                self.what
            )
        }
    }
}

/// The budget in bytes now in force.
pub fn limit() -> u64 {
    match LIMIT.load(Ordering::Relaxed) {
        0 => {
            let decided = std::env::var(ENV_VAR).ok().and_then(|v| parse_bytes(&v)).unwrap_or_else(default_limit);
            LIMIT.store(decided, Ordering::Relaxed);
            decided
        }
        limit => limit,
    }
}

/// Sets the budget (the command line's `--memory-budget`).
pub fn set_limit(bytes: u64) {
    LIMIT.store(bytes.max(1), Ordering::Relaxed);
}

/// The machine's real limit: a quarter of physical memory (`MemTotal` of
/// `/proc/meminfo`), and no more than half of what is left under the
/// process's address-space limit (`ulimit -v`: RLIMIT_AS less `VmSize`)
/// or under its cgroup's `memory.max` (less `memory.current`, for the
/// cgroup and each one above it).
pub fn default_limit() -> u64 {
    let read = |path: &str| std::fs::read_to_string(path).ok();
    let physical = limit_from_meminfo(read("/proc/meminfo").as_deref());
    let address_space =
        address_space_headroom(read("/proc/self/limits").as_deref(), read("/proc/self/status").as_deref());
    let cgroup = cgroup_headroom(read("/proc/self/cgroup").as_deref(), |file| read(&format!("/sys/fs/cgroup{file}")));
    [Some(physical), address_space.map(|h| h / 2), cgroup.map(|h| h / 2)]
        .into_iter()
        .flatten()
        .min()
        .unwrap_or(physical)
        .max(1)
}

/// What is left of the address-space limit (`Max address space` of
/// `/proc/self/limits`) above the process's `VmSize`; None when unlimited.
fn address_space_headroom(limits: Option<&str>, status: Option<&str>) -> Option<u64> {
    let line = limits?.lines().find(|l| l.starts_with("Max address space"))?;
    let soft: u64 = line.trim_start_matches("Max address space").split_whitespace().next()?.parse().ok()?;
    let used_kib: u64 = status?
        .lines()
        .find(|l| l.starts_with("VmSize:"))
        .and_then(|l| l.split_whitespace().nth(1))
        .and_then(|v| v.parse().ok())
        .unwrap_or(0);
    Some(soft.saturating_sub(used_kib * 1024))
}

/// The least headroom (`memory.max` − `memory.current`) of the process's
/// cgroup v2 (from `/proc/self/cgroup`'s `0::PATH`) and its ancestors;
/// None when no level has a limit. `read` reads a file under the cgroup root.
fn cgroup_headroom(cgroup: Option<&str>, read: impl Fn(&str) -> Option<String>) -> Option<u64> {
    let path = cgroup?.lines().find_map(|l| l.strip_prefix("0::"))?.trim_end_matches('/').to_owned();
    let mut level = path.as_str();
    let mut least: Option<u64> = None;
    loop {
        let max = read(&format!("{level}/memory.max")).and_then(|t| t.trim().parse::<u64>().ok());
        if let Some(max) = max {
            let current = read(&format!("{level}/memory.current")).and_then(|t| t.trim().parse::<u64>().ok());
            let headroom = max.saturating_sub(current.unwrap_or(0));
            least = Some(least.map_or(headroom, |l| l.min(headroom)));
        }
        match level.rfind('/') {
            Some(cut) if !level.is_empty() => level = &level[..cut],
            _ => break,
        }
    }
    least
}

/// A quarter of `MemTotal` in a `/proc/meminfo` text; 4 GiB where there is none.
fn limit_from_meminfo(meminfo: Option<&str>) -> u64 {
    let total = meminfo.and_then(|text| {
        let line = text.lines().find(|l| l.starts_with("MemTotal:"))?;
        let kib: u64 = line.split_whitespace().nth(1)?.parse().ok()?;
        Some(kib * 1024)
    });
    total.map_or(FALLBACK_BYTES, |t| t / 4)
}

/// Asks whether `needed` bytes for `what` fit the budget and, for a large
/// ask, whether the allocator can give them now: the bytes are reserved
/// fallibly and given back at once (no page is touched), so an address
/// space limit the budget did not see, or a budget set beyond the machine,
/// is a refusal with the numbers instead of an abort a moment later.
pub fn check(what: impl FnOnce() -> String, needed: u64) -> Result<(), BudgetError> {
    let limit = limit();
    let refused = |refused_by_system| BudgetError { what: what(), needed, limit, refused_by_system };
    if needed > limit {
        return Err(refused(false));
    }
    if needed >= PROBE_BYTES && !allocator_gives(needed) {
        return Err(refused(true));
    }
    Ok(())
}

/// Asks below this are not tried on the allocator (a failure there would
/// be the machine's last megabytes, not phongmix's ask).
const PROBE_BYTES: u64 = 64 << 20;

/// Whether the allocator gives `bytes` now (reserved and given back).
fn allocator_gives(bytes: u64) -> bool {
    usize::try_from(bytes).is_ok_and(|bytes| Vec::<u8>::new().try_reserve_exact(bytes).is_ok())
}

/// An empty vector with room for `count` items, asked of the budget and
/// then reserved fallibly: every large array phongmix makes starts here,
/// so neither a budget too generous for the machine nor an address-space
/// limit can abort the process — either is an error with the numbers.
pub fn try_vec<T>(what: impl FnOnce() -> String, count: usize) -> Result<Vec<T>, BudgetError> {
    reserve_within(limit(), what, count)
}

/// [`try_vec`] under `limit`.
fn reserve_within<T>(limit: u64, what: impl FnOnce() -> String, count: usize) -> Result<Vec<T>, BudgetError> {
    let needed = product(&[count as u64, std::mem::size_of::<T>() as u64]);
    let refused = |refused_by_system| BudgetError { what: what(), needed, limit, refused_by_system };
    if needed > limit {
        return Err(refused(false));
    }
    let mut items = Vec::new();
    match items.try_reserve_exact(count) {
        Ok(()) => Ok(items),
        Err(_) => Err(refused(true)),
    }
}

/// `count` copies of `value` in a vector made by [`try_vec`].
pub fn try_filled<T: Clone>(what: impl FnOnce() -> String, count: usize, value: T) -> Result<Vec<T>, BudgetError> {
    let mut items = try_vec(what, count)?;
    items.resize(count, value);
    Ok(items)
}

/// The items of `source`, collected into a vector made by [`try_vec`] with
/// room for as many as it says it has (its size hint's lower bound: exact
/// for slices, chunks, maps and the glTF readers).
pub fn try_collect<T>(what: impl FnOnce() -> String, source: impl Iterator<Item = T>) -> Result<Vec<T>, BudgetError> {
    let mut items = try_vec(what, source.size_hint().0)?;
    items.extend(source);
    Ok(items)
}

/// `a × b × …` in bytes, saturating (a product too large for u64 is refused, not wrapped).
pub fn product(factors: &[u64]) -> u64 {
    factors.iter().fold(1u64, |acc, &f| acc.saturating_mul(f))
}

/// Parses `1234`, `512K`, `64M`, `6G`, `1T` (binary units; a trailing `B`/`iB` is allowed).
pub fn parse_bytes(text: &str) -> Option<u64> {
    let t = text.trim().trim_end_matches(['B', 'b']).trim_end_matches(['i', 'I']);
    let (digits, shift) = match t.chars().last()? {
        'k' | 'K' => (&t[..t.len() - 1], 10),
        'm' | 'M' => (&t[..t.len() - 1], 20),
        'g' | 'G' => (&t[..t.len() - 1], 30),
        't' | 'T' => (&t[..t.len() - 1], 40),
        _ => (t, 0),
    };
    let value: f64 = digits.trim().parse().ok()?;
    let bytes = value * (1u64 << shift) as f64;
    (bytes.is_finite() && bytes >= 1.0 && bytes < u64::MAX as f64).then_some(bytes as u64)
}

/// `1.5 GiB`, `640 MiB`, `12 KiB`, `100 bytes`.
pub fn bytes_text(bytes: u64) -> String {
    const UNITS: [(&str, u64); 4] = [("TiB", 1 << 40), ("GiB", 1 << 30), ("MiB", 1 << 20), ("KiB", 1 << 10)];
    match UNITS.iter().find(|(_, size)| bytes >= *size) {
        Some((unit, size)) => format!("{:.1} {unit}", bytes as f64 / *size as f64),
        None => format!("{bytes} bytes"),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_default_is_a_quarter_of_physical_memory_or_4_gib() {
        assert_eq!(limit_from_meminfo(Some("MemTotal:       25165824 kB\nMemFree: 1 kB\n")), 6 << 30);
        assert_eq!(limit_from_meminfo(None), 4 << 30);
        assert_eq!(limit_from_meminfo(Some("no such line")), 4 << 30);
    }

    #[test]
    fn an_address_space_limit_leaves_its_headroom() {
        let limits = "Limit                     Soft Limit           Hard Limit           Units\n\
                      Max address space         4294967296           unlimited            bytes\n";
        let status = "Name:\tphongmix\nVmSize:\t 1048576 kB\n";
        assert_eq!(address_space_headroom(Some(limits), Some(status)), Some(3 << 30));
        let unlimited = "Max address space         unlimited            unlimited            bytes\n";
        assert_eq!(address_space_headroom(Some(unlimited), Some(status)), None);
        assert_eq!(address_space_headroom(None, None), None);
    }

    #[test]
    fn the_tightest_cgroup_level_decides() {
        let files = |file: &str| match file {
            "/user.slice/app/memory.max" => Some("max\n".to_owned()),
            "/user.slice/memory.max" => Some("2147483648\n".to_owned()),
            "/user.slice/memory.current" => Some("536870912\n".to_owned()),
            _ => None,
        };
        assert_eq!(cgroup_headroom(Some("0::/user.slice/app\n"), files), Some(3 << 29));
        assert_eq!(cgroup_headroom(Some("0::/\n"), |_| Some("max".to_owned())), None);
        assert_eq!(cgroup_headroom(None, files), None);
    }

    #[test]
    fn sizes_parse_in_binary_units() {
        assert_eq!(parse_bytes("2T"), Some(2 << 40));
        assert_eq!(parse_bytes("3k"), Some(3 << 10));
        assert_eq!(parse_bytes("6G"), Some(6 << 30));
        assert_eq!(parse_bytes("512MiB"), Some(512 << 20));
        assert_eq!(parse_bytes("1000"), Some(1000));
        assert_eq!(parse_bytes("1.5k"), Some(1536));
        // 16777216T is exactly 2^64 bytes: one past u64::MAX, refused (not saturated).
        for bad in ["", "G", "-1G", "nanG", "0", "1e30T", "16777216T"] {
            assert_eq!(parse_bytes(bad), None, "{bad}");
        }
        assert_eq!(parse_bytes("16777215T"), Some(16_777_215 << 40), "just below 2^64 still parses");
    }

    #[test]
    fn a_refusal_says_what_how_much_and_the_limit() {
        let err = BudgetError { what: "a mesh".into(), needed: 9 << 30, limit: 6 << 30, refused_by_system: false };
        let text = err.to_string();
        assert!(text.contains("a mesh needs 9.0 GiB") && text.contains("budget of 6.0 GiB"), "{text}");
        assert!(text.contains(ENV_VAR), "{text}");
        assert_eq!(product(&[u64::MAX, 2]), u64::MAX);
    }

    #[test]
    fn an_array_the_allocator_refuses_is_an_error_not_an_abort() {
        // A budget far beyond this machine (as a wrong --memory-budget
        // gives): 1 EiB (more than any address space maps, whatever the
        // overcommit policy) passes it, and the allocator's refusal comes
        // back as an error with the numbers.
        let err = reserve_within::<u64>(u64::MAX, || "a huge array".to_owned(), 1 << 57).unwrap_err();
        assert!(err.refused_by_system, "{err:?}");
        let text = err.to_string();
        assert!(
            text.starts_with("a huge array needs 1048576.0 TiB") && text.contains("more than the system would give"),
            "{text}"
        );
        assert!(!allocator_gives(1 << 60) && allocator_gives(PROBE_BYTES), "the probe asks the allocator");
        let over = reserve_within::<u64>(1 << 20, || "a large array".to_owned(), 1 << 20).unwrap_err();
        assert_eq!((over.needed, over.refused_by_system), (8 << 20, false));
        assert_eq!(try_filled(|| "a small array".to_owned(), 5, 1.5f32).unwrap(), [1.5; 5]);
        assert_eq!(try_collect(String::new, 0..4u8).unwrap(), [0, 1, 2, 3]);
    }
}
