//! Panics inside an FMU call, caught and logged as one fmi2Error line.
//!
//! `catch_unwind` stops a panic at the boundary, but the panic hook has run
//! before: the default one prints the message, and with `RUST_BACKTRACE` set a
//! backtrace, on the host's stderr. [`caught`] installs once a hook that stays
//! silent on threads inside an FMU call and hands every other panic to the
//! hook that was installed before, so a Rust host's own panics still print.

use std::cell::Cell;
use std::panic::{AssertUnwindSafe, catch_unwind, set_hook, take_hook};
use std::sync::Once;

thread_local! {
    /// How many FMU calls this thread is inside (calls can nest: a logger
    /// callback may call back into the FMU).
    static INSIDE: Cell<u32> = const { Cell::new(0) };
}

static INSTALL: Once = Once::new();

/// Runs `f`, catching a panic without printing it.
pub(crate) fn caught<R>(f: impl FnOnce() -> R) -> std::thread::Result<R> {
    INSTALL.call_once(|| {
        let previous = take_hook();
        set_hook(Box::new(move |info| {
            if INSIDE.with(Cell::get) == 0 {
                previous(info);
            }
        }));
    });
    INSIDE.with(|n| n.set(n.get() + 1));
    let result = catch_unwind(AssertUnwindSafe(f));
    INSIDE.with(|n| n.set(n.get() - 1));
    result
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_caught_panic_is_returned_and_the_depth_restored() {
        let r = caught(|| -> u32 { panic!("inside") });
        let payload = r.unwrap_err();
        assert_eq!(payload.downcast_ref::<&str>(), Some(&"inside"));
        assert_eq!(caught(|| 7).ok(), Some(7));
        assert_eq!(INSIDE.with(Cell::get), 0);
    }
}
