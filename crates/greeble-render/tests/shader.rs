//! The WGSL is parsed and validated by naga in a plain `cargo test`, without a GPU.

#![allow(clippy::unwrap_used, clippy::expect_used, reason = "a test: a failure is a bug to see, with its message")]

/// Parses and validates `source` with no optional capabilities (so that it
/// runs on WebGL2) and checks it has the entry points `entries`.
fn assert_validates(source: &str, entries: &[&str]) {
    let module = naga::front::wgsl::parse_str(source).expect("WGSL parses");
    naga::valid::Validator::new(naga::valid::ValidationFlags::all(), naga::valid::Capabilities::empty())
        .validate(&module)
        .expect("WGSL validates with no optional capabilities (so it runs on WebGL2)");
    for entry in entries {
        assert!(module.entry_points.iter().any(|e| e.name == *entry), "{entry}");
    }
}

#[test]
fn the_shader_validates() {
    assert_validates(
        greeble_render::renderer::SHADER_SOURCE,
        &["vs_instance", "fs_instance", "fs_instance_encoded", "vs_grid", "fs_grid", "fs_grid_encoded"],
    );
}

#[test]
fn the_view_texture_copy_validates() {
    assert_validates(
        greeble_render::view_texture::PRESENT_SOURCE,
        &["vs_present", "fs_present_encoded", "fs_present_as_read", "fs_present_decoded"],
    );
}
