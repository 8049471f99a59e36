//! Fuzz target `import_gltf`: bytes as a dropped .glb or .gltf: import, then round-trip and evaluate the document holding it.

#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| greeble_fuzz::targets::import_gltf(data));
