//! The progress hook: long-running library calls report their work through it, and the
//! caller decides how to show it (the command line draws a bar; by default nothing is shown).

use std::fmt;
use std::sync::Arc;

/// What a progress display receives. Calls may come from several threads at once.
pub trait Progress: Send + Sync {
    /// The work is `total` units of `unit` (e.g. "frames").
    fn start(&self, total: u64, unit: &str);
    /// `units` more are done.
    fn advance(&self, units: u64);
    /// What is being worked on now.
    fn message(&self, _text: &str) {}
    /// All work is done (or abandoned).
    fn finish(&self);
}

/// A shared, optional [`Progress`]: the default reports nowhere.
#[derive(Clone, Default)]
pub struct ProgressHook(Option<Arc<dyn Progress>>);

impl ProgressHook {
    /// Reports to `progress`.
    pub fn new(progress: impl Progress + 'static) -> Self {
        Self(Some(Arc::new(progress)))
    }

    /// See [`Progress::start`].
    pub fn start(&self, total: u64, unit: &str) {
        if let Some(progress) = &self.0 {
            progress.start(total, unit);
        }
    }

    /// See [`Progress::advance`].
    pub fn advance(&self, units: u64) {
        if let Some(progress) = &self.0 {
            progress.advance(units);
        }
    }

    /// See [`Progress::message`].
    pub fn message(&self, text: impl FnOnce() -> String) {
        if let Some(progress) = &self.0 {
            progress.message(&text());
        }
    }

    /// See [`Progress::finish`].
    pub fn finish(&self) {
        if let Some(progress) = &self.0 {
            progress.finish();
        }
    }
}

/// Two hooks are equal when they report to the same display (or both nowhere).
impl PartialEq for ProgressHook {
    fn eq(&self, other: &Self) -> bool {
        match (&self.0, &other.0) {
            (None, None) => true,
            (Some(a), Some(b)) => Arc::ptr_eq(a, b),
            _ => false,
        }
    }
}

impl fmt::Debug for ProgressHook {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(if self.0.is_some() { "ProgressHook(set)" } else { "ProgressHook(none)" })
    }
}
