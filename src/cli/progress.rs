//! Progress bars on stderr for the library's [`ProgressHook`], hidden with `--quiet` or when
//! stderr is not a terminal.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use mottrack_core::progress::{Progress, ProgressHook};
use std::io::IsTerminal;

struct Bar(ProgressBar);

impl Progress for Bar {
    fn start(&self, total: u64, unit: &str) {
        // A hook may run several phases (start ... finish, then start again).
        self.0.reset();
        self.0.set_length(total);
        let template = format!("{{spinner}} [{{elapsed_precise}}] {{bar:40}} {{pos}}/{{len}} {unit} {{msg}}");
        if let Ok(style) = ProgressStyle::with_template(&template) {
            self.0.set_style(style);
        }
    }

    fn advance(&self, units: u64) {
        self.0.inc(units);
    }

    fn message(&self, text: &str) {
        self.0.set_message(text.to_string());
    }

    fn finish(&self) {
        self.0.finish_and_clear();
    }
}

/// A bar on stderr, or no progress at all when `quiet` or stderr is not a terminal.
pub fn hook(quiet: bool) -> ProgressHook {
    if quiet || !std::io::stderr().is_terminal() {
        return ProgressHook::default();
    }
    ProgressHook::new(Bar(ProgressBar::with_draw_target(None, ProgressDrawTarget::stderr())))
}
