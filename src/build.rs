//! Build script: records the source revision (the commit hash, `+modified`
//! when the engine's tracked sources differ from it, `unknown` outside its
//! own git checkout) as `HOIST_SOURCE_REVISION`, for the report's header
//! and `manifest.json`.

use std::path::{Path, PathBuf};
use std::process::Command;

fn git(args: &[&str]) -> Option<String> {
    let out = Command::new("git")
        .arg("--no-optional-locks")
        .args(args)
        .output()
        .ok()?;
    out.status
        .success()
        .then(|| String::from_utf8_lossy(&out.stdout).trim().to_string())
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_default());
    // Only this package's own checkout counts (not a repository around a
    // vendored or unpacked copy).
    let own = git(&["rev-parse", "--show-toplevel"])
        .and_then(|t| Path::new(&t).canonicalize().ok())
        .zip(root.canonicalize().ok())
        .is_some_and(|(t, r)| t == r);
    let revision = match (own, git(&["rev-parse", "--short=12", "HEAD"])) {
        (true, Some(hash)) => {
            let modified = git(&[
                "status",
                "--porcelain",
                "--untracked-files=no",
                "--",
                "src",
                "Cargo.toml",
                "Cargo.lock",
            ])
            .is_some_and(|s| !s.is_empty());
            if modified { format!("{hash}+modified") } else { hash }
        }
        _ => "unknown".to_string(),
    };
    println!("cargo:rustc-env=HOIST_SOURCE_REVISION={revision}");
    // Re-run when HEAD moves or the index changes (a commit, a checkout);
    // only paths that exist (cargo re-runs for a missing one every time).
    if own {
        let branch = git(&["symbolic-ref", "-q", "HEAD"]);
        for f in ["HEAD", "index", "packed-refs"].into_iter().chain(branch.as_deref()) {
            if let Some(p) = git(&["rev-parse", "--git-path", f]).map(|p| root.join(p))
                && p.exists()
            {
                println!("cargo:rerun-if-changed={}", p.display());
            }
        }
    }
    println!("cargo:rerun-if-changed=src");
}
