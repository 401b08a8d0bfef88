//! The shader folder as the file system gives it: links out of the root, names that are not
//! UTF-8, files that cannot be read.

use super::{HEAD, diagnostics, folder, place, validate_json};
use crate::common::{json_lines, xtask};
use serde_json::Value;

#[test]
fn a_symbolic_link_out_of_the_root_is_refused_unread() {
    let outside = tempfile::tempdir().unwrap();
    let secret = outside.path().join("secret.glsl");
    std::fs::write(&secret, "THE RUNNER'S SECRET\n").unwrap();
    let dir = folder(&[(
        "main.frag",
        format!("{HEAD}#include \"lib.glsl\"\nvoid main() {{ fragColor = vec4(1.0); }}\n")
            .as_bytes(),
    )]);
    std::os::unix::fs::symlink(&secret, dir.path().join("lib.glsl")).unwrap();
    let out = xtask(&[
        "validate",
        "--shaders",
        dir.path().to_str().unwrap(),
        "--external",
        "off",
        "--format",
        "json",
    ]);
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(!text.contains("SECRET"), "{text}");
    assert_eq!(out.status.code(), Some(1));
    let lines = json_lines(&out);
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 1, "{d:?}");
    assert_eq!(place(d[0]), ("include".into(), "main.frag".into(), 3, 10));
    assert!(
        d[0]["message"]
            .as_str()
            .unwrap()
            .contains("outside the shader root")
    );
}

#[test]
fn names_that_are_not_utf8_are_each_reported_with_their_own_uri() {
    use std::os::unix::ffi::OsStrExt;
    let dir = folder(&[]);
    // Two names that a lossy conversion makes the same (`caf�.frag`), one of them broken.
    let broken = format!("{HEAD}void main() {{ fragColor = vec4(1.0) }}\n");
    let valid = format!("{HEAD}void main() {{ fragColor = vec4(1.0); }}\n");
    let a = dir
        .path()
        .join(std::ffi::OsStr::from_bytes(b"caf\xe9.frag"));
    let b = dir
        .path()
        .join(std::ffi::OsStr::from_bytes(b"caf\xe8.frag"));
    std::fs::write(&a, broken).unwrap();
    std::fs::write(&b, valid).unwrap();
    let (code, lines) = validate_json(dir.path(), &[]);
    assert_eq!(code, Some(1), "{lines:?}");
    let d = diagnostics(&lines);
    assert_eq!(d.len(), 2, "{d:?}");
    let files: Vec<&str> = d.iter().map(|d| d["file"].as_str().unwrap()).collect();
    assert!(
        files[0].ends_with("caf\\xe8.frag") && files[1].ends_with("caf\\xe9.frag"),
        "{files:?}"
    );
    assert!(d.iter().all(|d| d["code"] == "not-utf8"));
    // SARIF: each URI is the file's own bytes, percent-encoded.
    let out = xtask(&[
        "validate",
        "--shaders",
        dir.path().to_str().unwrap(),
        "--external",
        "off",
        "--format",
        "sarif",
    ]);
    let log: Value = serde_json::from_slice(&out.stdout).unwrap();
    let uris: Vec<String> = log["runs"][0]["results"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| {
            r["locations"][0]["physicalLocation"]["artifactLocation"]["uri"]
                .as_str()
                .unwrap()
                .to_string()
        })
        .collect();
    assert_eq!(uris.len(), 2);
    assert!(
        uris[0].ends_with("/caf%E8.frag") && uris[1].ends_with("/caf%E9.frag"),
        "{uris:?}"
    );
}

#[test]
fn an_unreadable_file_deep_inside_the_folder_is_named() {
    let dir = folder(&[]);
    let deep = dir.path().join("a/b");
    std::fs::create_dir_all(&deep).unwrap();
    // A dangling link: unreadable whoever runs the test (a permission is no obstacle to root).
    std::os::unix::fs::symlink(dir.path().join("gone.glsl"), deep.join("lib.glsl")).unwrap();
    let out = xtask(&["validate", "--shaders", dir.path().to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("a/b/lib.glsl"), "{err}");
}
