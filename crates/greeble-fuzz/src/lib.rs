//! # greeble-fuzz: hostile and random documents
//!
//! Greeble opens documents and share links from anyone, so every stage
//! (parsing, migration, validation, expressions, compilation, evaluation)
//! must stay bounded in time and memory by the input's size and the budget.
//! This crate holds what checks that:
//! - [`hostile`]: small documents that used to hang, crash or explode, one
//!   generator per class (tests, the benchmark `examples/hostile.rs`, seeds);
//! - [`generate`]: a structure-aware generator of plausible graphs (nodes
//!   of every kind, wires mostly forward, subgraphs, expressions), driven by
//!   `arbitrary` from fuzzer bytes;
//! - [`targets`]: the bodies of the fuzz targets, shared by cargo-fuzz
//!   (`fuzz/`) and by `cargo test` over the committed seed corpus.

pub mod generate;
pub mod hostile;
pub mod targets;
