//! The reference text that is made from the code is current.

/// `docs/config.md` is `fracnet show --keys`: a key added, removed or
/// redocumented in `src/config/` without it fails here.
#[test]
fn docs_config_md_is_the_generated_key_table() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/docs/config.md");
    let on_disk = std::fs::read_to_string(path).unwrap_or_default();
    assert!(
        on_disk == fracnet::config::keys::markdown(),
        "docs/config.md is stale: run `cargo run --release -- show --keys > docs/config.md`"
    );
}

/// Every built-in scene's description, from its one source
/// (`src/config/scenes.rs`), stands in the README's scene table.
#[test]
fn the_readme_describes_every_scene_as_fracnet_scenes_does() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap();
    for (name, about) in fracnet::config::SCENES {
        let row = format!("| `{name}` | {about} |");
        assert!(readme.contains(&row), "README.md lacks the scene row {row}");
    }
}
