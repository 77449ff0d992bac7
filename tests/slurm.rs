//! The Slurm array script on a real single-node Slurm (issue 5): `tests/slurm/run.sh` installs
//! slurm-wlm and munge when it can, starts private daemons on localhost, runs a tiny study as a
//! 3-task array with `studies/slurm/array.sbatch`, collects it and tears everything down. Where
//! the machine cannot run Slurm (not root, no apt, ports taken) it is skipped with the reason.

#[test]
fn study_runs_as_a_slurm_array() {
    let script = concat!(env!("CARGO_MANIFEST_DIR"), "/tests/slurm/run.sh");
    let out = std::process::Command::new("bash")
        .arg(script)
        .arg(env!("CARGO_BIN_EXE_pdstudy"))
        .output()
        .expect("bash runs");
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    match out.status.code() {
        Some(0) => assert!(text.contains("PASS"), "{text}"),
        Some(77) => eprintln!("skipped: {}", text.trim()),
        _ => panic!("the Slurm integration test failed:\n{text}"),
    }
}
