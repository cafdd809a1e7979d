//! Live-instance registry: the only global state of the layer.
//!
//! An `fmi2Component` handed to the importer is not a pointer but an opaque
//! handle looked up here, so a NULL, freed, foreign or random "pointer" is
//! recognised and answered with fmi2Error instead of being dereferenced.
//! Handles (also used for FMU states) come from one counter and are never
//! reused; they are scrambled by an odd multiplier (a bijection, so still
//! unique and non-zero) so that small integers are not valid handles.

use std::any::Any;
use std::collections::BTreeMap;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::{Arc, Mutex, MutexGuard, PoisonError};

type Entry = Arc<dyn Any + Send + Sync>;

static LIVE: Mutex<BTreeMap<usize, Entry>> = Mutex::new(BTreeMap::new());
static COUNTER: AtomicUsize = AtomicUsize::new(1);

/// Locks `mutex` even if a panic poisoned it: every panic inside the layer
/// is caught and turned into the error state of its instance, so the data is
/// still consistent enough to report errors and be freed.
pub(crate) fn lock<T: ?Sized>(mutex: &Mutex<T>) -> MutexGuard<'_, T> {
    mutex.lock().unwrap_or_else(PoisonError::into_inner)
}

/// A fresh, never reused, non-zero handle.
pub(crate) fn new_handle() -> usize {
    const SCRAMBLE: u64 = 0x9E37_79B9_7F4A_7C15;
    COUNTER
        .fetch_add(1, Ordering::Relaxed)
        .wrapping_mul(SCRAMBLE as usize)
}

/// Registers `item` and returns its handle.
pub(crate) fn insert<T: Send + 'static>(item: T) -> usize {
    let handle = new_handle();
    lock(&LIVE).insert(handle, Arc::new(Mutex::new(item)));
    handle
}

/// The live item of type `T` registered under `handle`.
pub(crate) fn lookup<T: Send + 'static>(handle: usize) -> Option<Arc<Mutex<T>>> {
    let entry = lock(&LIVE).get(&handle).cloned()?;
    entry.downcast::<Mutex<T>>().ok()
}

/// Unregisters and returns the item of type `T` under `handle` (items of
/// other types stay registered).
pub(crate) fn remove<T: Send + 'static>(handle: usize) -> Option<Arc<Mutex<T>>> {
    let mut live = lock(&LIVE);
    let item = live.get(&handle).cloned()?.downcast::<Mutex<T>>().ok()?;
    live.remove(&handle);
    Some(item)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn handles_are_typed_and_not_reused() {
        let a = insert(1u8);
        let b = insert(String::from("x"));
        assert_ne!(a, b);
        assert!(lookup::<u8>(a).is_some());
        assert!(lookup::<u16>(a).is_none());
        assert!(remove::<u16>(a).is_none());
        assert!(remove::<u8>(a).is_some());
        assert!(lookup::<u8>(a).is_none());
        assert!(remove::<String>(b).is_some());
        assert!((0..1000).all(|i| lookup::<u8>(i).is_none()));
    }
}
