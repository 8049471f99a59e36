//! Hostile documents, one generator per class: each is small (most fit a
//! share link) and once hung, crashed or exhausted memory somewhere. Every
//! class must be refused with a problem naming a node, or evaluate within
//! the budget and the deadline.

use serde_json::{Value, json};

/// A hostile class: its name, what it does, and a document of it.
pub struct Class {
    pub name: &'static str,
    pub what: &'static str,
    pub document: fn() -> String,
}

/// Every class, in the order the benchmark reports them.
pub const CLASSES: [Class; 14] = [
    Class {
        name: "values-explosion",
        what: "values nodes multiplied into one another, ending in done (no detail between them)",
        document: || values_explosion(24, 10),
    },
    Class { name: "random-chain", what: "a chain of 20,000 random nodes", document: || random_chain(20_000) },
    Class { name: "wide-root", what: "20,000 detail nodes on the root", document: || wide_root(20_000) },
    Class { name: "wide-random", what: "one random node with 100,000 alternatives", document: || wide_random(100_000) },
    Class { name: "long-expression", what: "one expression of 200,000 terms", document: || long_expression(200_000) },
    Class { name: "long-name", what: "a node named with 3,000,000 characters", document: || long_name(3_000_000) },
    Class {
        name: "many-subgraphs",
        what: "20,000 subgraphs in the library, one of them instanced",
        document: || many_subgraphs(20_000),
    },
    Class {
        name: "value-lists",
        what: "forty two-value lists in a row before one detail",
        document: || value_lists(40),
    },
    Class {
        name: "nested-instances",
        what: "subgraph instances nested 3,000 deep",
        document: || nested_instances(3_000),
    },
    Class { name: "huge-budget", what: "an exploding tree asking for a 32M budget", document: huge_budget },
    Class {
        name: "detail-chain",
        what: "a chain of 20,000 details, each on the last",
        document: || detail_chain(20_000),
    },
    Class {
        name: "culled-work",
        what: "a million points per placement, every one dropped by keep = 0",
        document: culled_work,
    },
    Class { name: "deep-json", what: "JSON nested 100,000 deep in a field", document: || deep_json(100_000) },
    Class {
        name: "nested-values",
        what: "5,000 one-value values nodes in a row (a long scope)",
        document: || nested_values(5_000),
    },
];

fn document(nodes: Vec<Value>, wires: Vec<Value>, subgraphs: Vec<Value>, settings: Value) -> String {
    json!({ "format": "greeble", "version": 2, "name": "hostile", "settings": settings,
            "nodes": nodes, "wires": wires, "subgraphs": subgraphs })
    .to_string()
}

fn root() -> Value {
    json!({ "id": "root", "kind": "root" })
}

fn cube(id: &str, selection: Value) -> Value {
    json!({ "id": id, "kind": "detail", "shape": "cube", "selection": selection, "scale": 0.5, "up": [1, 0, 0] })
}

fn wire(from: &str, to: &str) -> Value {
    json!({ "from": from, "to": to })
}

/// `levels` values nodes of `count` values each, in a chain ending in `done`.
pub fn values_explosion(levels: usize, count: usize) -> String {
    let mut nodes = vec![root()];
    let mut wires = Vec::new();
    let mut last = "root".to_owned();
    for i in 0..levels {
        let id = format!("v{i}");
        nodes.push(json!({ "id": id, "kind": "values", "variable": format!("x{i}"),
                           "values": { "from": 0, "to": 1, "count": count } }));
        wires.push(wire(&last, &id));
        last = id;
    }
    nodes.push(json!({ "id": "end", "kind": "done" }));
    wires.push(wire(&last, "end"));
    document(nodes, wires, vec![], json!({}))
}

/// A detail with a chain of `n` random nodes below it, ending in a detail.
pub fn random_chain(n: usize) -> String {
    let mut nodes = vec![root(), cube("base", json!({ "kind": "centre" }))];
    let mut wires = vec![wire("root", "base")];
    let mut last = "base".to_owned();
    for i in 0..n {
        let id = format!("r{i}");
        nodes.push(json!({ "id": id, "kind": "random" }));
        wires.push(wire(&last, &id));
        last = id;
    }
    nodes.push(cube("top", json!({ "kind": "face_up" })));
    wires.push(wire(&last, "top"));
    document(nodes, wires, vec![], json!({}))
}

/// `n` detail nodes wired to the root.
pub fn wide_root(n: usize) -> String {
    let mut nodes = vec![root()];
    let mut wires = Vec::new();
    for i in 0..n {
        let id = format!("d{i}");
        nodes.push(cube(&id, json!({ "kind": "centre" })));
        wires.push(wire("root", &id));
    }
    document(nodes, wires, vec![], json!({}))
}

/// A library of `n` small subgraphs (a cube each), the first instanced on
/// the root: what the library panel and its thumbnails must bear.
pub fn many_subgraphs(n: usize) -> String {
    let subgraphs = (0..n)
        .map(|i| {
            json!({ "id": format!("s{i}"), "name": format!("Subgraph {i}"), "params": [],
                    "nodes": [{ "id": "in", "kind": "input" }, cube("part", json!({ "kind": "centre" }))],
                    "wires": [wire("in", "part")] })
        })
        .collect();
    let instance = json!({ "id": "uses", "kind": "instance", "subgraph": "s0" });
    document(vec![root(), instance], vec![wire("root", "uses")], subgraphs, json!({}))
}

/// One random node choosing among `n` details.
pub fn wide_random(n: usize) -> String {
    let mut nodes = vec![root(), json!({ "id": "pick", "kind": "random" })];
    let mut wires = vec![wire("root", "pick")];
    for i in 0..n {
        let id = format!("a{i}");
        nodes.push(cube(&id, json!({ "kind": "centre" })));
        wires.push(wire("pick", &id));
    }
    document(nodes, wires, vec![], json!({}))
}

/// A detail whose scale is a sum of `terms` ones.
pub fn long_expression(terms: usize) -> String {
    let expression = vec!["1"; terms].join("+");
    let node = json!({ "id": "long", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" },
                       "scale": expression });
    document(vec![root(), node], vec![wire("root", "long")], vec![], json!({}))
}

/// One detail whose name is `chars` letters (a share link of a few
/// kilobytes: a run of one letter deflates to almost nothing).
pub fn long_name(chars: usize) -> String {
    let node = json!({ "id": "named", "kind": "detail", "name": "W".repeat(chars), "shape": "cube",
                       "selection": { "kind": "centre" } });
    document(vec![root(), node], vec![wire("root", "named")], vec![], json!({}))
}

/// `levels` two-value lists in a row, then one detail reading the last.
pub fn value_lists(levels: usize) -> String {
    let mut nodes = vec![root()];
    let mut wires = Vec::new();
    let mut last = "root".to_owned();
    for i in 0..levels {
        let id = format!("l{i}");
        nodes.push(json!({ "id": id, "kind": "values", "variable": format!("x{i}"), "values": [0, 1] }));
        wires.push(wire(&last, &id));
        last = id;
    }
    let read = format!("0.1 + 0.01 * x{}", levels.saturating_sub(1));
    nodes.push(
        json!({ "id": "leaf", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" }, "scale": read }),
    );
    wires.push(wire(&last, "leaf"));
    document(nodes, wires, vec![], json!({}))
}

/// Subgraphs `s0` .. `s{depth-1}`, each instancing the next; the last places a cube.
pub fn nested_instances(depth: usize) -> String {
    let mut subgraphs = Vec::new();
    for i in 0..depth {
        let (nodes, wires) = if i + 1 < depth {
            let next = json!({ "id": "next", "kind": "instance", "subgraph": format!("s{}", i + 1) });
            (vec![json!({ "id": "in", "kind": "input" }), next], vec![wire("in", "next")])
        } else {
            (
                vec![json!({ "id": "in", "kind": "input" }), cube("cube", json!({ "kind": "centre" }))],
                vec![wire("in", "cube")],
            )
        };
        subgraphs.push(json!({ "id": format!("s{i}"), "name": format!("level {i}"), "nodes": nodes, "wires": wires }));
    }
    let first = json!({ "id": "first", "kind": "instance", "subgraph": "s0" });
    document(vec![root(), first], vec![wire("root", "first")], subgraphs, json!({}))
}

/// A tree that explodes (six faces, recursively) with the largest budget a document may ask for.
pub fn huge_budget() -> String {
    let sub = json!({ "id": "faces", "name": "faces", "nodes": [
        { "id": "in", "kind": "input" },
        { "id": "face", "kind": "detail", "shape": "cube", "selection": { "kind": "cube_faces", "axes": "xyz" },
          "scale": 0.5, "up": [1, 0, 0] },
        { "id": "again", "kind": "instance", "subgraph": "faces" }
    ], "wires": [ { "from": "in", "to": "face" }, { "from": "face", "to": "again" } ] });
    let nodes = vec![
        root(),
        cube("base", json!({ "kind": "centre" })),
        json!({ "id": "tree", "kind": "instance", "subgraph": "faces" }),
    ];
    let wires = vec![wire("root", "base"), wire("base", "tree")];
    document(nodes, wires, vec![sub], json!({ "budget": 32_000_000, "max_depth": 12 }))
}

/// A chain of `n` details, each on the top face of the last.
pub fn detail_chain(n: usize) -> String {
    let mut nodes = vec![root()];
    let mut wires = Vec::new();
    let mut last = "root".to_owned();
    for i in 0..n {
        let id = format!("c{i}");
        nodes.push(cube(&id, json!({ "kind": "face_up" })));
        wires.push(wire(&last, &id));
        last = id;
    }
    document(nodes, wires, vec![], json!({}))
}

/// A million points on each of a million placements, every one dropped by `keep`.
pub fn culled_work() -> String {
    let many = |id: &str, keep: f64| {
        json!({ "id": id, "kind": "detail", "shape": "cube", "selection": { "kind": "scatter", "n": 1_048_576 },
                "scale": 0.01, "variation": { "keep": keep } })
    };
    let nodes = vec![root(), cube("base", json!({ "kind": "centre" })), many("first", 1.0), many("dropped", 0.0)];
    let wires = vec![wire("root", "base"), wire("base", "first"), wire("first", "dropped")];
    document(nodes, wires, vec![], json!({}))
}

/// A node field holding arrays nested `depth` deep.
pub fn deep_json(depth: usize) -> String {
    let nested = format!("{}{}", "[".repeat(depth), "]".repeat(depth));
    format!(
        r#"{{"format": "greeble", "version": 2, "nodes": [{{"id": "root", "kind": "root"}},
            {{"id": "deep", "kind": "detail", "shape": "cube", "selection": {{"kind": "centre"}}, "scale": {nested}}}]}}"#
    )
}

/// `n` values nodes of one value each in a row, then a detail reading the first.
pub fn nested_values(n: usize) -> String {
    let mut nodes = vec![root()];
    let mut wires = Vec::new();
    let mut last = "root".to_owned();
    for i in 0..n {
        let id = format!("n{i}");
        nodes.push(json!({ "id": id, "kind": "values", "variable": format!("y{i}"), "values": [0.5] }));
        wires.push(wire(&last, &id));
        last = id;
    }
    nodes.push(
        json!({ "id": "leaf", "kind": "detail", "shape": "cube", "selection": { "kind": "centre" }, "scale": "y0" }),
    );
    wires.push(wire(&last, "leaf"));
    document(nodes, wires, vec![], json!({}))
}
