//! luz-shader as a library in a user's build tooling: the fixture project's own xtask
//! (`tests/fixtures/projects/lantern/xtask`, a crate of its own that depends on luz-shader by
//! path and declares luz's naga patch) validates the project and checks its snapshots
//! through the API, and takes the findings as values.

use std::process::Command;

use crate::common::text;

#[test]
fn the_fixture_s_own_xtask_validates_it_through_the_library() {
    let root = luz_test_support::root();
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    // The workspace's target folder, where a second run finds the first's build. The xtask is
    // built as a project builds its own (cargo's default profile, its own features): nothing
    // of luz's build is shared, and at opt-level 0 it is built in about a third of the time.
    // Without debug info (which nothing here reads) and without incremental state (a build
    // that starts from nothing reuses none), the build takes about two thirds of the time.
    let target = std::env::var_os("CARGO_TARGET_DIR").unwrap_or_else(|| root.join("target").into());
    let o = Command::new(cargo)
        .args([
            "run",
            "--quiet",
            "--locked",
            "--manifest-path",
            "xtask/Cargo.toml",
        ])
        .current_dir(root.join("tests/fixtures/projects/lantern"))
        .env("CARGO_TARGET_DIR", target)
        .env("CARGO_PROFILE_DEV_DEBUG", "false")
        .env("CARGO_INCREMENTAL", "0")
        .output()
        .expect("cargo runs");
    assert_eq!(o.status.code(), Some(0), "{}", text(&o));
    assert!(
        text(&o).contains("lantern: 7 permutations, 0 errors, 6 snapshots match"),
        "{}",
        text(&o)
    );
}
