//! Records the git commit the binary was built from, for the Parquet metadata (SPEC §4).
fn main() {
    let commit = std::process::Command::new("git")
        .args(["rev-parse", "HEAD"])
        .output()
        .ok()
        .filter(|o| o.status.success())
        .and_then(|o| String::from_utf8(o.stdout).ok())
        .map(|s| s.trim().to_string())
        .unwrap_or_else(|| "unknown".to_string());
    println!("cargo:rustc-env=PDSTUDY_GIT_COMMIT={commit}");
    // HEAD names the branch; a commit moves the branch's ref (a file under refs, or a line of
    // packed-refs) and always appends to logs/HEAD, which is the one path sure to change.
    println!("cargo:rerun-if-changed=.git/HEAD");
    println!("cargo:rerun-if-changed=.git/refs");
    println!("cargo:rerun-if-changed=.git/packed-refs");
    println!("cargo:rerun-if-changed=.git/logs/HEAD");
}
