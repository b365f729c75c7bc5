//! A small cache of models assembled from parameter sets ([`Recent`]; the drivetrain keeps one
//! per thread, see `assemble` in `src/drivetrain.rs` for why not a `static`).
//!
//! Assembling a model (chain, state space, eigenproblem, modal basis, step limits) costs some
//! 80 000 instructions; it depends on the parameters alone and is deterministic, so two
//! simulations of equal parameters can share one. An importer that instantiates, resets,
//! restores FMU states or initializes a few parameter sets in turn (a parameter study, a
//! fuzzer, several instances in one process) then assembles each set once instead of at every
//! switch. [`Recent`] keeps the `N` most recently used entries; [`shared`] looks a key up in a
//! `Mutex<Recent>` (a `static`) and builds outside the lock on a miss, so threads never wait
//! for each other's assembly.
//!
//! Keys are compared with `==`: a key that is not equal to itself (a NaN field) never matches
//! and is built every time, so the cache never shares a model between parameter sets that are
//! not equal.

use std::sync::{Arc, Mutex};

/// The `N` most recently used `(key, value)` pairs, most recent first.
#[derive(Debug)]
pub struct Recent<K, V, const N: usize> {
    entries: Vec<(K, Arc<V>)>,
}

impl<K: PartialEq + Clone, V, const N: usize> Recent<K, V, N> {
    /// An empty cache (usable in a `static`).
    pub const fn new() -> Self {
        Self {
            entries: Vec::new(),
        }
    }

    /// The value stored for a key equal to `key`, which becomes the most recent entry.
    pub fn get(&mut self, key: &K) -> Option<Arc<V>> {
        let i = self.entries.iter().position(|(k, _)| k == key)?;
        let entry = self.entries.remove(i);
        let value = Arc::clone(&entry.1);
        self.entries.insert(0, entry);
        Some(value)
    }

    /// Store `value` for `key` as the most recent entry, replacing an entry of an equal key
    /// and dropping the least recently used one beyond `N`.
    pub fn insert(&mut self, key: K, value: Arc<V>) {
        self.entries.retain(|(k, _)| *k != key);
        self.entries.insert(0, (key, value));
        self.entries.truncate(N);
    }

    /// Number of entries (at most `N`).
    pub fn len(&self) -> usize {
        self.entries.len()
    }

    /// Whether the cache holds nothing.
    pub fn is_empty(&self) -> bool {
        self.entries.is_empty()
    }
}

impl<K: PartialEq + Clone, V, const N: usize> Default for Recent<K, V, N> {
    fn default() -> Self {
        Self::new()
    }
}

/// The value cached in `cache` for `key`, or `build()`'s, which is then cached. `build` runs
/// without the lock held; an error is returned as it is and caches nothing. A lock poisoned by
/// a panic elsewhere is used as it is (the cache holds only finished entries, never a half
/// update), so no panic comes from here.
pub fn shared<K, V, E, const N: usize>(
    cache: &Mutex<Recent<K, V, N>>,
    key: &K,
    build: impl FnOnce() -> Result<V, E>,
) -> Result<Arc<V>, E>
where
    K: PartialEq + Clone,
{
    let lock = || {
        cache
            .lock()
            .unwrap_or_else(|poisoned| poisoned.into_inner())
    };
    if let Some(v) = lock().get(key) {
        return Ok(v);
    }
    let v = Arc::new(build()?);
    lock().insert(key.clone(), Arc::clone(&v));
    Ok(v)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::Cell;

    #[test]
    fn builds_once_per_key_and_keeps_the_most_recent_n() {
        static CACHE: Mutex<Recent<u32, String, 2>> = Mutex::new(Recent::new());
        let builds = Cell::new(0);
        let get = |k: u32| {
            shared(&CACHE, &k, || {
                builds.set(builds.get() + 1);
                Ok::<_, ()>(format!("model {k}"))
            })
            .unwrap()
        };
        assert_eq!(*get(1), "model 1");
        assert_eq!(*get(2), "model 2");
        assert_eq!(*get(1), "model 1");
        assert_eq!(builds.get(), 2, "1 and 2 are cached");
        // 3 evicts the least recently used, which is 2 (1 was used after it)
        get(3);
        assert_eq!(builds.get(), 3);
        get(1);
        assert_eq!(builds.get(), 3, "1 stayed");
        get(2);
        assert_eq!(builds.get(), 4, "2 was evicted and is built again");
        assert_eq!(CACHE.lock().unwrap().len(), 2);
    }

    #[test]
    fn shares_one_value_between_equal_keys() {
        let cache: Mutex<Recent<(i32, i32), Vec<f64>, 4>> = Mutex::new(Recent::new());
        let a = shared(&cache, &(1, 2), || Ok::<_, ()>(vec![1.0; 3])).unwrap();
        let b = shared(&cache, &(1, 2), || -> Result<Vec<f64>, ()> {
            panic!("an equal key must not build again")
        })
        .unwrap();
        assert!(Arc::ptr_eq(&a, &b));
    }

    #[test]
    fn a_key_unequal_to_itself_never_matches() {
        // f64::NAN != f64::NAN: a parameter set with a NaN field is never shared
        let cache: Mutex<Recent<f64, u8, 4>> = Mutex::new(Recent::new());
        let builds = Cell::new(0);
        for _ in 0..3 {
            shared(&cache, &f64::NAN, || {
                builds.set(builds.get() + 1);
                Ok::<_, ()>(0)
            })
            .unwrap();
        }
        assert_eq!(builds.get(), 3);
    }

    #[test]
    fn an_error_is_returned_and_caches_nothing() {
        let cache: Mutex<Recent<u8, u8, 4>> = Mutex::new(Recent::new());
        let e = shared(&cache, &7, || Err::<u8, _>("parameter k_s: must be > 0"));
        assert_eq!(e.unwrap_err(), "parameter k_s: must be > 0");
        assert!(cache.lock().unwrap().is_empty());
        assert_eq!(*shared(&cache, &7, || Ok::<_, ()>(3)).unwrap(), 3);
    }
}
