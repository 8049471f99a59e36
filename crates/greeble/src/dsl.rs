//! The paper's DSL: detail generation as a free monad.
//!
//! A [`DetailGen<A>`] is a forest of details with open ends ("pure nodes")
//! that carry values of type `A`. [`DetailGen::bind`] replaces every open end
//! by a forest computed from its value, which is how what follows an open end
//! can depend on it (the paper's Fig. 3); [`DetailGen::then`] is bind that
//! ignores the value (the paper's `do` sequencing). Building is eager and
//! pure; [`DetailGen::to_program`] compiles the forest for evaluation.
//!
//! Recursion ([`recursive`]) ties a knot: the forest refers to itself, and
//! evaluation unfolds it up to the depth and size limits.

use std::collections::HashMap;
use std::sync::Arc;
use std::sync::atomic::{AtomicU64, Ordering};

use crate::asset::MeshAsset;
use crate::program::{Alternative, NodeId, Program, ProgramBuilder, ProgramError};
use crate::{Step, random};

/// A detail forest with open ends carrying values of type `A`.
#[derive(Clone, Debug, PartialEq)]
pub struct DetailGen<A> {
    trees: Vec<Tree<A>>,
}

/// One tree of a [`DetailGen`].
#[derive(Clone, Debug, PartialEq)]
pub enum Tree<A> {
    /// An open end carrying a value: what is bound next is grafted here.
    Pure(A),
    /// A detail and the forest placed on each of its placements.
    Detail(Step, DetailGen<A>),
    /// One of several weighted forests, picked per placement.
    Choice { key: u64, alternatives: Vec<(f32, DetailGen<A>)> },
    /// The body of a recursive definition; [`Tree::Recur`] inside refers to it.
    Fix(FixId, DetailGen<A>),
    /// A reference to the enclosing [`Tree::Fix`] with the same id.
    Recur(FixId),
}

/// Names one [`recursive`] definition.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct FixId(u64);

/// `detail d`: one detail with one open end below it.
pub fn detail(step: impl Into<Step>) -> DetailGen<()> {
    DetailGen { trees: vec![Tree::Detail(step.into(), pure(()))] }
}

/// `pure a`: a single open end carrying `a` (places nothing).
pub fn pure<A>(value: A) -> DetailGen<A> {
    DetailGen { trees: vec![Tree::Pure(value)] }
}

/// `branch [g1, ..., gn]`: the forests side by side; all their open ends stay open.
pub fn branch<A>(gens: impl IntoIterator<Item = DetailGen<A>>) -> DetailGen<A> {
    DetailGen { trees: gens.into_iter().flat_map(|g| g.trees).collect() }
}

/// `pureBranch [v1, ..., vn]`: n open ends carrying the values.
pub fn pure_branch<A>(values: impl IntoIterator<Item = A>) -> DetailGen<A> {
    DetailGen { trees: values.into_iter().map(Tree::Pure).collect() }
}

/// `done`: no open end, so nothing is grafted below (`branch []`).
pub fn done<A>() -> DetailGen<A> {
    DetailGen { trees: Vec::new() }
}

/// A random pick among weighted alternatives, made per placement of the
/// parent. The stream's key is derived from the alternatives' content; use
/// [`choose_keyed`] to name it.
pub fn choose<A>(alternatives: impl IntoIterator<Item = (f32, DetailGen<A>)>) -> DetailGen<A> {
    let alternatives: Vec<_> = alternatives.into_iter().collect();
    let key = random::key_of_words(
        alternatives.iter().flat_map(|(w, g)| [w.to_bits(), g.trees.len() as u32, g.detail_count() as u32]),
    );
    DetailGen { trees: vec![Tree::Choice { key, alternatives }] }
}

/// [`choose`] with an explicit random key.
pub fn choose_keyed<A>(key: u64, alternatives: impl IntoIterator<Item = (f32, DetailGen<A>)>) -> DetailGen<A> {
    DetailGen { trees: vec![Tree::Choice { key, alternatives: alternatives.into_iter().collect() }] }
}

/// A forest that refers to itself: `body` receives the forest being defined
/// and returns its definition (an infinite tree, trimmed at evaluation).
///
/// Binding after a recursive forest binds at the open ends of every
/// unfolding, as in the infinite tree it stands for.
pub fn recursive<A>(body: impl FnOnce(DetailGen<A>) -> DetailGen<A>) -> DetailGen<A> {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    let id = FixId(NEXT.fetch_add(1, Ordering::Relaxed));
    let definition = body(DetailGen { trees: vec![Tree::Recur(id)] });
    DetailGen { trees: vec![Tree::Fix(id, definition)] }
}

impl<A> DetailGen<A> {
    /// The trees of the forest.
    pub fn trees(&self) -> &[Tree<A>] {
        &self.trees
    }

    /// Monadic bind: every open end carrying `a` is replaced by `f(a)`.
    pub fn bind<B>(self, mut f: impl FnMut(A) -> DetailGen<B>) -> DetailGen<B> {
        self.bind_with(&mut f)
    }

    fn bind_with<B>(self, f: &mut impl FnMut(A) -> DetailGen<B>) -> DetailGen<B> {
        let mut trees = Vec::with_capacity(self.trees.len());
        for tree in self.trees {
            match tree {
                Tree::Pure(value) => trees.extend(f(value).trees),
                Tree::Detail(step, children) => trees.push(Tree::Detail(step, children.bind_with(f))),
                Tree::Choice { key, alternatives } => trees.push(Tree::Choice {
                    key,
                    alternatives: alternatives.into_iter().map(|(w, g)| (w, g.bind_with(f))).collect(),
                }),
                Tree::Fix(id, body) => trees.push(Tree::Fix(id, body.bind_with(f))),
                Tree::Recur(id) => trees.push(Tree::Recur(id)),
            }
        }
        DetailGen { trees }
    }

    /// Sequencing (`a >> b`): `next` grafted at every open end.
    pub fn then<B: Clone>(self, next: DetailGen<B>) -> DetailGen<B> {
        self.bind(|_| next.clone())
    }

    /// Maps the values at the open ends.
    pub fn map<B>(self, mut f: impl FnMut(A) -> B) -> DetailGen<B> {
        self.bind(|a| pure(f(a)))
    }

    /// The values at the open ends, in order (not looking inside recursion).
    pub fn open_ends(&self) -> Vec<&A> {
        let mut ends = Vec::new();
        self.collect_ends(&mut ends);
        ends
    }

    fn collect_ends<'a>(&'a self, ends: &mut Vec<&'a A>) {
        for tree in &self.trees {
            match tree {
                Tree::Pure(value) => ends.push(value),
                Tree::Detail(_, children) | Tree::Fix(_, children) => children.collect_ends(ends),
                Tree::Choice { alternatives, .. } => alternatives.iter().for_each(|(_, g)| g.collect_ends(ends)),
                Tree::Recur(_) => {}
            }
        }
    }

    /// How many detail nodes the forest holds (each recursive body counted once).
    pub fn detail_count(&self) -> usize {
        self.trees
            .iter()
            .map(|tree| match tree {
                Tree::Pure(_) | Tree::Recur(_) => 0,
                Tree::Detail(_, children) => 1 + children.detail_count(),
                Tree::Fix(_, children) => children.detail_count(),
                Tree::Choice { alternatives, .. } => alternatives.iter().map(|(_, g)| g.detail_count()).sum(),
            })
            .sum()
    }

    /// Compiles the forest for evaluation; open ends place nothing. Each
    /// instance's `origin` is the index of the program node that made it.
    pub fn to_program(&self) -> Result<Program, ProgramError> {
        self.to_program_with_meshes(Vec::new())
    }

    /// [`DetailGen::to_program`] with a mesh table: `Shape::Mesh(MeshId(k))`
    /// places `meshes[k]`.
    pub fn to_program_with_meshes(&self, meshes: Vec<Arc<MeshAsset>>) -> Result<Program, ProgramError> {
        let mut compiler = Compiler { builder: ProgramBuilder::new(), fixes: HashMap::new() };
        for mesh in meshes {
            compiler.builder.mesh(mesh);
        }
        let roots = compiler.forest(self);
        compiler.builder.finish(roots)
    }
}

struct Compiler {
    builder: ProgramBuilder,
    fixes: HashMap<FixId, NodeId>,
}

impl Compiler {
    fn forest<A>(&mut self, forest: &DetailGen<A>) -> Vec<NodeId> {
        let mut ids = Vec::with_capacity(forest.trees.len());
        for tree in &forest.trees {
            match tree {
                Tree::Pure(_) => {}
                Tree::Detail(step, children) => {
                    let id = self.builder.detail(*step, None);
                    let children = self.forest(children);
                    self.builder.set_children(id, children);
                    ids.push(id);
                }
                Tree::Choice { key, alternatives } => {
                    let id = self.builder.choice(*key);
                    let alternatives = alternatives
                        .iter()
                        .map(|(weight, g)| Alternative { weight: *weight, nodes: self.forest(g) })
                        .collect();
                    self.builder.set_alternatives(id, alternatives);
                    ids.push(id);
                }
                // A reference means the nearest enclosing definition: copies of one
                // definition may since have been bound to different continuations.
                Tree::Fix(fix, body) => {
                    let id = self.builder.group();
                    let outer = self.fixes.insert(*fix, id);
                    let children = self.forest(body);
                    match outer {
                        Some(outer) => self.fixes.insert(*fix, outer),
                        None => self.fixes.remove(fix),
                    };
                    self.builder.set_children(id, children);
                    ids.push(id);
                }
                // A reference escaping its definition refers to nothing.
                Tree::Recur(fix) => ids.extend(self.fixes.get(fix).copied()),
            }
        }
        ids
    }
}
