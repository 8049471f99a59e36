//! The documents of `assets/examples/`, built into the app for its
//! Examples menu (a test checks that none is missing).

/// (file name, JSON text), the first being the one the app opens on.
pub const EXAMPLES: [(&str, &str); 6] = [
    ("greebled-tower.json", include_str!("../../../assets/examples/greebled-tower.json")),
    ("scifi-panel.json", include_str!("../../../assets/examples/scifi-panel.json")),
    ("railing.json", include_str!("../../../assets/examples/railing.json")),
    ("hull.json", include_str!("../../../assets/examples/hull.json")),
    ("paper-fig2.json", include_str!("../../../assets/examples/paper-fig2.json")),
    ("paper-fig3.json", include_str!("../../../assets/examples/paper-fig3.json")),
];

/// The example the app opens on.
pub fn startup() -> greeble_graph::Document {
    // The built-in examples are valid (a test says so); an empty document is the fallback.
    greeble_graph::Document::from_json(EXAMPLES[0].1).unwrap_or_else(|_| greeble_graph::Document::new("Untitled"))
}
