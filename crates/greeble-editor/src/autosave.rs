//! Autosave: the document is written to browser storage (debounced) after
//! every change, and restored when the page loads.
//!
//! Each tab writes its own slot (`greeble.autosave.<tab>`), so two tabs never
//! overwrite each other's work. A tab keeps its id across reloads (session
//! storage), so a reload restores that tab's own work; a new tab restores the
//! most recent slot of any tab and says so. Only the newest [`MAX_SLOTS`]
//! slots are kept. The policy is here, behind [`Store`], so it is tested
//! natively; `web.rs` supplies the browser's storage.

use serde::{Deserialize, Serialize};

/// Where slots live (localStorage in the browser).
pub trait Store {
    fn get(&self, key: &str) -> Option<String>;
    fn set(&mut self, key: &str, value: &str) -> Result<(), String>;
    fn remove(&mut self, key: &str);
    fn keys(&self) -> Vec<String>;
}

const PREFIX: &str = "greeble.autosave.";
/// Slots kept, newest first; older tabs' work goes.
pub const MAX_SLOTS: usize = 8;
/// A change is written once no other change came for this long.
pub const DEBOUNCE_MS: f64 = 400.0;

#[derive(Serialize, Deserialize)]
struct Slot {
    saved_at_ms: f64,
    document: String,
}

/// What was found on load.
pub struct Restored {
    pub document: greeble_graph::Document,
    pub saved_at_ms: f64,
    /// Written by this tab before a reload (else by another or a closed tab).
    pub own: bool,
}

/// The autosave of one tab.
pub struct Autosave {
    tab: String,
    /// The document revision last written, and the time of the last change not yet written.
    written: Option<u64>,
    pending_since: Option<(u64, f64)>,
}

impl Autosave {
    pub fn new(tab: &str) -> Autosave {
        Autosave { tab: tab.to_owned(), written: None, pending_since: None }
    }

    fn key(&self) -> String {
        format!("{PREFIX}{}", self.tab)
    }

    /// The work to restore: this tab's slot, else the newest one. Slots that
    /// cannot be read (a newer Greeble's, damaged) are skipped, not deleted.
    pub fn restore(&self, store: &dyn Store) -> Option<Restored> {
        let read = |key: &str| -> Option<(f64, greeble_graph::Document)> {
            let slot: Slot = serde_json::from_str(&store.get(key)?).ok()?;
            Some((slot.saved_at_ms, greeble_graph::Document::from_json(&slot.document).ok()?))
        };
        if let Some((saved_at_ms, document)) = read(&self.key()) {
            return Some(Restored { document, saved_at_ms, own: true });
        }
        let newest = store.keys().into_iter().filter(|k| k.starts_with(PREFIX)).filter_map(|k| read(&k)).max_by(|a, b| a.0.total_cmp(&b.0))?;
        Some(Restored { document: newest.1, saved_at_ms: newest.0, own: false })
    }

    /// Marks `revision` as already stored (the document just restored).
    pub fn mark_written(&mut self, revision: u64) {
        self.written = Some(revision);
    }

    /// Whether `revision` is not stored yet (the app keeps waking up until it is).
    pub fn is_pending(&self, revision: u64) -> bool {
        self.written != Some(revision)
    }

    /// Called every frame: writes `document` once it has stayed unchanged at
    /// `revision` for [`DEBOUNCE_MS`]. Returns an error to show when storage
    /// refuses (full, or disabled).
    pub fn tick(&mut self, store: &mut dyn Store, revision: u64, now_ms: f64, document: impl FnOnce() -> String) -> Result<bool, String> {
        if self.written == Some(revision) {
            return Ok(false);
        }
        match self.pending_since {
            Some((r, since)) if r == revision => {
                if now_ms - since < DEBOUNCE_MS {
                    return Ok(false);
                }
            }
            _ => {
                self.pending_since = Some((revision, now_ms));
                return Ok(false);
            }
        }
        let slot = serde_json::to_string(&Slot { saved_at_ms: now_ms, document: document() }).expect("slots serialise");
        self.written = Some(revision);
        self.pending_since = None;
        store.set(&self.key(), &slot).map_err(|e| format!("autosave failed ({e}); save the document to keep it"))?;
        self.prune(store);
        Ok(true)
    }

    /// Keeps the newest slots only (this tab's always).
    fn prune(&self, store: &mut dyn Store) {
        let mut slots: Vec<(f64, String)> = store
            .keys()
            .into_iter()
            .filter(|k| k.starts_with(PREFIX) && *k != self.key())
            .map(|k| (store.get(&k).and_then(|v| serde_json::from_str::<Slot>(&v).ok()).map_or(0.0, |s| s.saved_at_ms), k))
            .collect();
        slots.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (_, key) in slots.into_iter().skip(MAX_SLOTS - 1) {
            store.remove(&key);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    #[derive(Default)]
    struct Memory(BTreeMap<String, String>);
    impl Store for Memory {
        fn get(&self, key: &str) -> Option<String> {
            self.0.get(key).cloned()
        }
        fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
            self.0.insert(key.into(), value.into());
            Ok(())
        }
        fn remove(&mut self, key: &str) {
            self.0.remove(key);
        }
        fn keys(&self) -> Vec<String> {
            self.0.keys().cloned().collect()
        }
    }

    fn doc(name: &str) -> String {
        greeble_graph::Document::new(name).to_json()
    }

    #[test]
    fn writes_after_the_debounce_and_restores_on_reload() {
        let mut store = Memory::default();
        let mut a = Autosave::new("a");
        assert!(!a.tick(&mut store, 1, 0.0, || doc("one")).unwrap(), "a change starts the wait");
        assert!(!a.tick(&mut store, 2, 100.0, || doc("two")).unwrap(), "another change restarts it");
        assert!(!a.tick(&mut store, 2, 300.0, || doc("two")).unwrap());
        assert!(a.tick(&mut store, 2, 600.0, || doc("two")).unwrap());
        assert!(!a.tick(&mut store, 2, 2000.0, || doc("two")).unwrap(), "written once");
        let reloaded = Autosave::new("a").restore(&store).unwrap();
        assert!(reloaded.own);
        assert_eq!(reloaded.document.name, "two");
    }

    #[test]
    fn tabs_keep_their_own_slots() {
        let mut store = Memory::default();
        let (mut a, mut b) = (Autosave::new("a"), Autosave::new("b"));
        for (t, now) in [(1, 0.0), (1, 500.0)] {
            a.tick(&mut store, t, now, || doc("tab a")).unwrap();
        }
        for (t, now) in [(1, 1000.0), (1, 1500.0)] {
            b.tick(&mut store, t, now, || doc("tab b")).unwrap();
        }
        assert_eq!(Autosave::new("a").restore(&store).unwrap().document.name, "tab a", "b did not overwrite a");
        let fresh = Autosave::new("c").restore(&store).unwrap();
        assert_eq!((fresh.document.name.as_str(), fresh.own), ("tab b", false), "a new tab gets the newest work");
        // Many tabs: only the newest slots stay.
        for i in 0..20 {
            let mut t = Autosave::new(&format!("t{i}"));
            t.tick(&mut store, 1, 2000.0 + i as f64 * 1000.0, || doc("x")).unwrap();
            t.tick(&mut store, 1, 2500.0 + i as f64 * 1000.0, || doc("x")).unwrap();
        }
        assert_eq!(store.keys().len(), MAX_SLOTS);
        store.set("greeble.autosave.zz", "{not json").unwrap();
        assert!(Autosave::new("zz").restore(&store).is_some(), "a damaged slot is skipped");
    }
}
