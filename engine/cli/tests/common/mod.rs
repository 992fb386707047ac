//! Helpers shared by the CLI tests: run the real `engine` binary from the repository root.
// Each test file compiles this module on its own and uses a subset of it.
#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

/// Run `engine ARGS` in the repository root.
pub fn engine(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_engine"))
        .args(args)
        .current_dir(repo())
        .output()
        .expect("engine runs")
}

/// The repository root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// Output bytes as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// A shipped model file's text (path from the repository root), to be varied by a test.
pub fn model_text(rel: &str) -> String {
    std::fs::read_to_string(repo().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

/// Write `text` as `name` into a fresh temporary directory (kept alive by the returned guard).
pub fn write_model(name: &str, text: &str) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("temporary directory");
    let p = dir.path().join(name);
    std::fs::write(&p, text).expect("model written");
    (dir, p)
}
