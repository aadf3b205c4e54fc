//! Stopping long work early: the editor's Cancel sets a [`Cancel`], the
//! worker doing the work polls it between steps small enough that it
//! stops within a fraction of a second (an import polls it while parsing,
//! between its stages, and between MikkTSpace's face ranges).

use std::cell::RefCell;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

thread_local! {
    /// The request the work on this thread polls ([`scope`]).
    static CURRENT: RefCell<Option<Cancel>> = const { RefCell::new(None) };
}

/// A request to stop, shared by whoever may ask (a clone) and the work
/// that polls it. The default is never cancelled.
#[derive(Clone, Debug, Default)]
pub struct Cancel(Arc<AtomicBool>);

impl Cancel {
    /// A request not yet made.
    pub fn new() -> Self {
        Self::default()
    }

    /// Asks the work to stop.
    pub fn cancel(&self) {
        self.0.store(true, Ordering::Relaxed);
    }

    /// Whether stopping was asked for.
    pub fn is_cancelled(&self) -> bool {
        self.0.load(Ordering::Relaxed)
    }
}

/// Runs `work` with `cancel` as this thread's request: [`requested`] and
/// [`current`] see it (so the stages of an import poll it without each
/// taking it as an argument). Helper threads get it through [`current`].
pub fn scope<T>(cancel: &Cancel, work: impl FnOnce() -> T) -> T {
    struct Restore(Option<Cancel>);
    impl Drop for Restore {
        fn drop(&mut self) {
            CURRENT.with(|current| *current.borrow_mut() = self.0.take());
        }
    }
    let _restore = Restore(CURRENT.with(|current| current.replace(Some(cancel.clone()))));
    work()
}

/// This thread's request (a never-cancelled one outside [`scope`]), to
/// hand to the threads that help with the work.
pub fn current() -> Cancel {
    CURRENT.with(|current| current.borrow().clone()).unwrap_or_default()
}

/// Whether the work on this thread was asked to stop.
pub fn requested() -> bool {
    CURRENT.with(|current| current.borrow().as_ref().is_some_and(Cancel::is_cancelled))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_clone_sees_the_request() {
        let asked = Cancel::new();
        let work = asked.clone();
        assert!(!work.is_cancelled());
        assert!(!scope(&work, requested));
        asked.cancel();
        assert!(work.is_cancelled());
        assert!(scope(&work, || requested() && current().is_cancelled()));
        assert!(!requested() && !current().is_cancelled(), "outside the scope: never cancelled");
    }
}
