//! What the frame-time benches share.

use std::time::Duration;

/// The median of `times`, in milliseconds (the machines are noisy: a
/// median, not a mean).
pub fn median_ms(mut times: Vec<Duration>) -> f64 {
    times.sort();
    times[times.len() / 2].as_secs_f64() * 1e3
}
