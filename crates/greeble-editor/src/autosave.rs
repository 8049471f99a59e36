//! Autosave: the document is written to browser storage (debounced) after
//! every change, and restored when the page loads.
//!
//! Each page writes its own slot (`greeble.autosave.<tab>`), so two tabs never
//! overwrite each other's work. A tab remembers its last slot across reloads
//! (session storage), so a reload restores that tab's own work; a new tab
//! restores the most recent slot of any tab and says so. Only the newest [`MAX_SLOTS`]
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

/// The work to restore: the slot `previous` (this tab's, before a reload),
/// else the newest one. Slots that cannot be read (a newer Greeble's,
/// damaged) are skipped, not deleted.
pub fn restore(store: &dyn Store, previous: Option<&str>) -> Option<Restored> {
    let read = |key: &str| -> Option<(f64, greeble_graph::Document)> {
        let slot: Slot = serde_json::from_str(&store.get(key)?).ok()?;
        Some((slot.saved_at_ms, greeble_graph::Document::from_json(&slot.document).ok()?))
    };
    if let Some((saved_at_ms, document)) = previous.and_then(|tab| read(&format!("{PREFIX}{tab}"))) {
        return Some(Restored { document, saved_at_ms, own: true });
    }
    let newest = store
        .keys()
        .into_iter()
        .filter(|k| k.starts_with(PREFIX))
        .filter_map(|k| read(&k))
        .max_by(|a, b| a.0.total_cmp(&b.0))?;
    Some(Restored { document: newest.1, saved_at_ms: newest.0, own: false })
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
    pub fn tick(
        &mut self,
        store: &mut dyn Store,
        revision: u64,
        now_ms: f64,
        document: impl FnOnce() -> String,
    ) -> Result<bool, String> {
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
        let slot = serde_json::to_string(&Slot { saved_at_ms: now_ms, document: document() })
            .map_err(|e| format!("autosave failed ({e}); save the document to keep it"))?;
        self.pending_since = None;
        // Storage full: drop other tabs' older slots and try once more.
        let written = store.set(&self.key(), &slot).or_else(|_| {
            self.prune(store, 0);
            store.set(&self.key(), &slot)
        });
        written.map_err(|e| format!("autosave failed ({e}); save the document to keep it"))?;
        self.written = Some(revision);
        self.prune(store, MAX_SLOTS - 1);
        Ok(true)
    }

    /// Keeps the `keep` newest slots of other tabs (and this tab's).
    fn prune(&self, store: &mut dyn Store, keep: usize) {
        let mut slots: Vec<(f64, String)> = store
            .keys()
            .into_iter()
            .filter(|k| k.starts_with(PREFIX) && *k != self.key())
            .map(|k| {
                (store.get(&k).and_then(|v| serde_json::from_str::<Slot>(&v).ok()).map_or(0.0, |s| s.saved_at_ms), k)
            })
            .collect();
        slots.sort_by(|a, b| b.0.total_cmp(&a.0));
        for (_, key) in slots.into_iter().skip(keep) {
            store.remove(&key);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeMap;

    /// Storage in memory; with a capacity, `set` fails past it (like a full localStorage).
    #[derive(Default)]
    struct Memory(BTreeMap<String, String>, Option<usize>);
    impl Store for Memory {
        fn get(&self, key: &str) -> Option<String> {
            self.0.get(key).cloned()
        }
        fn set(&mut self, key: &str, value: &str) -> Result<(), String> {
            let used: usize = self.0.iter().filter(|(k, _)| *k != key).map(|(_, v)| v.len()).sum();
            if self.1.is_some_and(|cap| used + value.len() > cap) {
                return Err("quota exceeded".into());
            }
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
        let reloaded = restore(&store, Some("a")).unwrap();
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
        assert_eq!(restore(&store, Some("a")).unwrap().document.name, "tab a", "b did not overwrite a");
        let fresh = restore(&store, None).unwrap();
        assert_eq!((fresh.document.name.as_str(), fresh.own), ("tab b", false), "a new tab gets the newest work");
        // Many tabs: only the newest slots stay.
        for i in 0..20 {
            let mut t = Autosave::new(&format!("t{i}"));
            t.tick(&mut store, 1, 2000.0 + i as f64 * 1000.0, || doc("x")).unwrap();
            t.tick(&mut store, 1, 2500.0 + i as f64 * 1000.0, || doc("x")).unwrap();
        }
        assert_eq!(store.keys().len(), MAX_SLOTS);
        store.set("greeble.autosave.zz", "{not json").unwrap();
        assert!(restore(&store, Some("zz")).is_some(), "a damaged slot is skipped");
    }

    #[test]
    fn a_full_store_drops_other_tabs_slots_and_retries() {
        let mut store = Memory::default();
        for (i, tab) in ["old", "older"].iter().enumerate() {
            let mut t = Autosave::new(tab);
            t.tick(&mut store, 1, i as f64, || doc(tab)).unwrap();
            t.tick(&mut store, 1, 1000.0 + i as f64, || doc(tab)).unwrap();
        }
        let one_slot = store.0.values().next().unwrap().len();
        store.1 = Some(one_slot * 2 + one_slot / 2);
        let mut mine = Autosave::new("mine");
        mine.tick(&mut store, 1, 5000.0, || doc("mine")).unwrap();
        assert!(mine.tick(&mut store, 1, 6000.0, || doc("mine")).unwrap(), "written after making room");
        assert!(!mine.is_pending(1));
        assert_eq!(restore(&store, Some("mine")).unwrap().document.name, "mine");
    }
}
