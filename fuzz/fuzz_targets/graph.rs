//! Fuzz target `graph`: A plausible graph from the structure-aware generator: round-trip, compile, evaluate.

#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| greeble_fuzz::targets::graph(data));
