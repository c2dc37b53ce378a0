//! Running the `stickwhirl` binary from an integration test. Included by `#[path]` (not
//! through `common/mod.rs`) so that each test binary compiles only these helpers.

use std::path::PathBuf;
use std::process::Command;

/// Runs `stickwhirl args…` in the repository root: (success, stdout, stderr).
pub fn stickwhirl(args: &[&str]) -> (bool, String, String) {
    let out = Command::new(env!("CARGO_BIN_EXE_stickwhirl"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("binary runs");
    (
        out.status.success(),
        String::from_utf8_lossy(&out.stdout).into(),
        String::from_utf8_lossy(&out.stderr).into(),
    )
}

/// A path for `name` in a folder of this test binary and process, which later runs of the
/// same test overwrite and which is kept after a failure for reading.
#[allow(dead_code)] // not every binary that runs the program writes files by name
pub fn tmp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!(
        "stickwhirl-{}-{}",
        env!("CARGO_CRATE_NAME"),
        std::process::id()
    ));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}
