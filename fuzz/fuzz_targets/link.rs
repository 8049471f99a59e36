//! Fuzz target `link`: Bytes as a share link: decode, round-trip, share again, evaluate.

#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| greeble_fuzz::targets::link(data));
