//! Fuzz target `expression`: Bytes as an expression: parse, read its text back, evaluate.

#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| greeble_fuzz::targets::expression(data));
