//! The variations gallery's state: generations of variants of the document
//! (docs/variations.md). A variant is made a candidate at a time: the
//! candidate is drawn and validated here (cheap), evaluated by the
//! evaluation client off the UI thread, and kept or drawn again from its
//! answer, with the same criteria as `greeble variations`, so the gallery's
//! variants are the command's. Variants arrive one by one; the artist may
//! stop a generation, and every earlier generation stays until the gallery
//! holds [`MAX_GENERATIONS`].

use std::sync::Arc;

use greeble_graph::Document;
use greeble_graph::variations::{self, ATTEMPTS, Quality, VariationError, VariationSettings};
use greeble_worker::{Limits, Outcome};

use crate::editor::Snapshot;
use crate::evaluation::{Job, Purpose};

/// The oldest generation goes when a new one would make more than this.
pub const MAX_GENERATIONS: usize = 8;
/// A candidate's evaluation stops after this long.
const DEADLINE_MS: f64 = 10_000.0;
/// Snapshot revisions of variants start here (the document's count up from 0).
const FIRST_REVISION: u64 = 1 << 48;

/// One variant's place in a generation.
pub enum Slot {
    /// Waiting for its next candidate (`attempt`) to be drawn.
    Waiting {
        attempt: u64,
    },
    /// A candidate is being evaluated.
    Evaluating {
        attempt: u64,
        candidate: variations::Variant,
        problems: Vec<greeble_graph::Problem>,
    },
    Made(Made),
    /// The generation was stopped before it was made.
    Stopped,
}

/// A variant made: its document, what was done, and its evaluation (its
/// thumbnail, and the viewport's preview while it is hovered).
pub struct Made {
    pub document: Document,
    pub changes: Vec<String>,
    pub snapshot: Snapshot,
    /// Its thumbnail's key (see [`crate::thumbnails::Thumbnails::draw_variant`]).
    pub key: String,
}

/// Variants of one set of parents with one seed.
pub struct Generation {
    pub parents: Vec<Document>,
    baselines: Vec<Quality>,
    pub settings: VariationSettings,
    pub slots: Vec<Slot>,
    /// Where it came from, for people ("the document", "more like 3").
    pub origin: String,
    /// Its number since the gallery opened (thumbnail keys use it).
    pub number: u64,
    /// When it was started (ms, the app's clock) and how long its first
    /// variant took to be made (for the page's timings).
    started_ms: f64,
    pub first_made_ms: Option<f64>,
}

impl Generation {
    /// How many of its variants are made.
    pub fn made(&self) -> usize {
        self.slots.iter().filter(|s| matches!(s, Slot::Made(_))).count()
    }

    /// Whether any variant is still to be made.
    pub fn running(&self) -> bool {
        self.slots.iter().any(|s| matches!(s, Slot::Waiting { .. } | Slot::Evaluating { .. }))
    }
}

/// The gallery: its settings and its generations.
pub struct Gallery {
    /// The settings of the next generation (its seed goes up by one after each).
    pub settings: VariationSettings,
    pub generations: Vec<Generation>,
    /// The generation shown.
    pub shown: usize,
    /// Variants marked for crossing, by generation number and index.
    pub marked: Vec<(u64, usize)>,
    /// The variant under the pointer (its generation's index and its own).
    pub hovered: Option<(usize, usize)>,
    made_generations: u64,
    revisions: u64,
}

impl Default for Gallery {
    fn default() -> Self {
        Gallery {
            settings: VariationSettings::default(),
            generations: Vec::new(),
            shown: 0,
            marked: Vec::new(),
            hovered: None,
            made_generations: 0,
            revisions: FIRST_REVISION,
        }
    }
}

impl Gallery {
    /// Starts a generation from `parents`, each with the quality its
    /// variants must keep; it is shown, and the seed moves on for the next.
    /// Returns the keys of the thumbnails of a generation that went.
    pub fn start(
        &mut self,
        parents: Vec<(Document, Quality)>,
        origin: String,
        now_ms: f64,
    ) -> Result<Vec<String>, VariationError> {
        let (parents, baselines): (Vec<Document>, Vec<Quality>) = parents.into_iter().unzip();
        variations::check(&parents, &self.settings)?;
        self.made_generations += 1;
        let settings = self.settings.clone();
        let slots = (0..settings.count).map(|_| Slot::Waiting { attempt: 0 }).collect();
        self.generations.push(Generation {
            parents,
            baselines,
            settings,
            slots,
            origin,
            number: self.made_generations,
            started_ms: now_ms,
            first_made_ms: None,
        });
        self.settings.seed = self.settings.seed.wrapping_add(1);
        let mut gone = Vec::new();
        if self.generations.len() > MAX_GENERATIONS {
            let old = self.generations.remove(0);
            self.marked.retain(|(g, _)| *g != old.number);
            gone =
                old.slots.into_iter().filter_map(|s| if let Slot::Made(m) = s { Some(m.key) } else { None }).collect();
        }
        self.shown = self.generations.len() - 1;
        self.hovered = None;
        Ok(gone)
    }

    /// Stops every generation: variants not made yet are not made.
    pub fn stop(&mut self) {
        for generation in &mut self.generations {
            for slot in &mut generation.slots {
                if matches!(slot, Slot::Waiting { .. } | Slot::Evaluating { .. }) {
                    *slot = Slot::Stopped;
                }
            }
        }
    }

    /// Whether a variant is still to be made.
    pub fn running(&self) -> bool {
        self.generations.iter().any(Generation::running)
    }

    /// The next candidate to evaluate: of the newest running generation,
    /// its first variant waiting. Candidates that do not validate are
    /// passed over here, without evaluating them. `allowance` caps the
    /// instances as it caps the document's own evaluation (what the browser
    /// can hold); within it, candidates are judged as the command judges them.
    pub fn next_job(&mut self, allowance: u64) -> Option<Job> {
        let generation = self.generations.iter_mut().rev().find(|g| g.running())?;
        if generation.slots.iter().any(|s| matches!(s, Slot::Evaluating { .. })) {
            return None;
        }
        let (k, attempt) = generation
            .slots
            .iter()
            .enumerate()
            .find_map(|(k, s)| if let Slot::Waiting { attempt } = s { Some((k, *attempt)) } else { None })?;
        for attempt in attempt..=ATTEMPTS {
            // Past the last attempt: the parent itself, which evaluates.
            let candidate = if attempt < ATTEMPTS {
                variations::candidate(&generation.parents, &generation.settings, k, attempt)
            } else {
                variations::unchanged(&generation.parents[variations::parent_of(&generation.parents, k)])
            };
            let problems = candidate.document.validate();
            if attempt < ATTEMPTS && problems.iter().any(greeble_graph::Problem::is_error) {
                continue;
            }
            let document = candidate.document.clone();
            generation.slots[k] = Slot::Evaluating { attempt, candidate, problems };
            let purpose = Purpose::Variant { generation: generation.number, index: k, attempt };
            let limits = Limits { max_instances: Some(allowance), deadline_ms: DEADLINE_MS };
            return Some(Job { purpose, document, limits });
        }
        None
    }

    /// Takes a candidate's evaluation: the variant is made (its snapshot is
    /// returned, to draw its thumbnail under the variant's key), or its
    /// next candidate waits.
    pub fn take(
        &mut self,
        generation: u64,
        index: usize,
        attempt: u64,
        outcome: Outcome,
        now_ms: f64,
    ) -> Option<(String, Snapshot)> {
        let revision = self.revisions;
        let generation = self.generations.iter_mut().find(|g| g.number == generation)?;
        let slot = generation.slots.get_mut(index)?;
        if !matches!(slot, Slot::Evaluating { attempt: expected, .. } if *expected == attempt) {
            return None;
        }
        let Slot::Evaluating { candidate, problems, .. } = std::mem::replace(slot, Slot::Stopped) else { return None };
        let baseline = &generation.baselines[variations::parent_of(&generation.parents, index)];
        let budget = candidate.document.settings.budget;
        let kept = outcome.evaluated.filter(|e| {
            let quality = Quality::judge(&problems, &e.evaluation.report, budget);
            attempt == ATTEMPTS || quality.is_ok_and(|q| q.acceptable(baseline))
        });
        let Some(evaluated) = kept else {
            // Drawn again; past the parent itself (which did not evaluate in time), stopped.
            if attempt < ATTEMPTS {
                *slot = Slot::Waiting { attempt: attempt + 1 };
            }
            return None;
        };
        self.revisions += 1;
        generation.first_made_ms.get_or_insert(now_ms - generation.started_ms);
        let meshes = Arc::new(candidate.document.assets.iter().map(|a| a.mesh().clone()).collect());
        let snapshot = Snapshot::new(evaluated, revision, meshes);
        let key = format!("{}{}/{index}", crate::thumbnails::VARIANT_KEY, generation.number);
        let made = Made { document: candidate.document, changes: candidate.changes, snapshot: snapshot.clone(), key };
        let key = made.key.clone();
        *slot = Slot::Made(made);
        Some((key, snapshot))
    }

    /// The variant at `index` of the generation shown, when it is made.
    pub fn made(&self, generation: usize, index: usize) -> Option<&Made> {
        match self.generations.get(generation)?.slots.get(index)? {
            Slot::Made(made) => Some(made),
            _ => None,
        }
    }

    /// The hovered variant's evaluation, for the viewport.
    pub fn preview(&self) -> Option<&Snapshot> {
        let (g, k) = self.hovered?;
        self.made(g, k).map(|m| &m.snapshot)
    }

    /// Marks or unmarks a variant for crossing.
    pub fn toggle_mark(&mut self, generation: usize, index: usize) {
        let Some(number) = self.generations.get(generation).map(|g| g.number) else { return };
        match self.marked.iter().position(|m| *m == (number, index)) {
            Some(at) => {
                self.marked.remove(at);
            }
            None => self.marked.push((number, index)),
        }
    }

    pub fn is_marked(&self, generation: usize, index: usize) -> bool {
        self.generations.get(generation).is_some_and(|g| self.marked.contains(&(g.number, index)))
    }

    /// The marked variants, with their quality, as parents of a generation.
    pub fn marked_parents(&self) -> Vec<(Document, Quality)> {
        self.marked
            .iter()
            .filter_map(|(number, index)| {
                let g = self.generations.iter().position(|g| g.number == *number)?;
                let made = self.made(g, *index)?;
                Some((made.document.clone(), quality_of(&made.document, &made.snapshot)))
            })
            .collect()
    }
}

/// The quality a variant's own variants must keep: from its validation and
/// the evaluation it was made with.
pub fn quality_of(document: &Document, snapshot: &Snapshot) -> Quality {
    Quality::counted(&document.validate(), &snapshot.evaluation.report)
}
