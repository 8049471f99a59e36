//! Fuzz target `import_obj`: bytes as a dropped .obj: import, then round-trip and evaluate the document holding it.

#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| greeble_fuzz::targets::import_obj(data));
