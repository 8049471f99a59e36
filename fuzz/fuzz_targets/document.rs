//! Fuzz target `document`: Bytes as a document file: load, round-trip, validate, compile, evaluate (small limits).

#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| greeble_fuzz::targets::document(data));
