//! The scenes (SPEC §2): validation scenes against analytic values, what a scene allocates and
//! computes, parameter errors, and the command line.

use pdstudy::measure::{CrackObserver, RunMetrics};
use pdstudy::model::HeterogeneitySeed;
use pdstudy::scene::run::run;
use pdstudy::scene::{Observer, RunOutcome, RunRequest, SceneKind, SnapshotAt};

/// One run without snapshots or observer; the setup error, if any.
fn try_run(
    kind: SceneKind,
    p: &pdstudy::scene::Params,
) -> Result<RunOutcome, pdstudy::scene::run::SetupError> {
    run(RunRequest {
        scene: kind,
        params: p,
        seed: HeterogeneitySeed {
            base_seed: 1,
            seed_index: 0,
        },
        snapshots: vec![],
        deadline: None,
        observer: None,
    })
}

fn go(kind: SceneKind, sets: &[(&str, &str)], snapshots: Vec<SnapshotAt>) -> RunOutcome {
    let mut p = kind.defaults();
    for (k, v) in sets {
        p.set_text(k, v).unwrap();
    }
    run(RunRequest {
        scene: kind,
        params: &p,
        seed: HeterogeneitySeed {
            base_seed: 1,
            seed_index: 0,
        },
        snapshots,
        deadline: None,
        observer: None,
    })
    .unwrap()
}

// Uniaxial tension (SPEC §2, issue 3): the interior axial strain of a plate pulled by σ equals
// σ/E within 2 % at m = 6 (measured +0.84 %: the PD boundary layer near the loaded rows).
#[test]
fn tension_plate_strain_is_sigma_over_e() {
    let o = go(SceneKind::TensionPlate, &[], vec![]);
    let v = o.validation.expect("a validation result");
    println!("{v:?}, {} ADR iterations", o.steps);
    assert!(v.error.abs() < 0.02, "{v:?}");
    assert!((v.expected - 1.0e6 / 13.3e9).abs() < 1e-15);
    // Static equilibrium: U = W/2 (Clapeyron) to the ADR tolerance.
    assert!(o.energy_error < 1e-3, "{}", o.energy_error);
}

// Wave propagation: the longitudinal pulse travels at √(E/(ρ(1−ν²))) within 3 % (measured
// −1.25 % at Δx = 0.5 mm, m = 6; PD dispersion slows the pulse slightly).
#[test]
fn wave_speed_is_plane_stress_longitudinal() {
    let o = go(SceneKind::Wave, &[], vec![]);
    let v = o.validation.expect("a validation result");
    let cl = (13.3e9f64 / (2460.0 * (1.0 - 1.0 / 9.0))).sqrt();
    println!("{v:?}");
    assert!((v.expected / cl - 1.0).abs() < 1e-12);
    assert!(v.error.abs() < 0.03, "{v:?}");
    // Undamped: K + U conserved.
    assert!(o.energy_error < 1e-2, "{}", o.energy_error);
}

// SPEC §2, issue 3 item 6: a dynamic plate run carries no ADR state, no damping terms, and
// takes no damage field unless snapshots or samples are requested.
#[test]
fn a_scene_computes_only_what_it_needs() {
    let coarse = [("scene.resolution", "0.25"), ("loading.end_time", "10e-6")];
    let plain = go(SceneKind::NotchedPlate, &coarse, vec![]);
    assert!(!plain.used_relaxation && !plain.damped);
    assert_eq!(plain.damage_evaluations, 0);
    assert!(plain.snapshots.is_empty());
    let snaps = vec![
        SnapshotAt::Step(5),
        SnapshotAt::Time(5e-6),
        SnapshotAt::Final,
    ];
    let with = go(SceneKind::NotchedPlate, &coarse, snaps);
    assert_eq!(with.damage_evaluations, 3);
    assert_eq!(
        with.snapshots.iter().map(|s| s.step).collect::<Vec<_>>()[0],
        5
    );
    assert_eq!(with.snapshots.len(), 3);
    // The snapshot at 5 µs is the first step at or after it.
    let s = &with.snapshots[1];
    assert!(s.time >= 5e-6 && s.time - with.dt < 5e-6, "{}", s.time);
    // Same physics with or without snapshots.
    assert_eq!(plain.energies, with.energies);
}

// Parameter errors name the key and the reason.
#[test]
fn bad_parameters_are_refused_with_their_key() {
    let mut p = SceneKind::NotchedPlate.defaults();
    let e = p.set_text("loading.lod", "1").unwrap_err().to_string();
    assert!(e.contains("did you mean `loading.load`"), "{e}");
    let e = p
        .set_text("scene.horizon_factor", "0.5")
        .unwrap_err()
        .to_string();
    assert!(e.starts_with("scene.horizon_factor:"), "{e}");
    let e = p.set_text("heterogeneity", "1.0").unwrap_err().to_string();
    assert!(e.starts_with("heterogeneity:"), "{e}");
    p.set_text("material.poisson_ratio", "0.2").unwrap();
    let r = try_run(SceneKind::NotchedPlate, &p);
    let e = r.expect_err("ν = 0.2 refused").to_string();
    assert!(
        e.contains("material.poisson_ratio") && e.contains("1/3"),
        "{e}"
    );
    let mut p = SceneKind::NotchedPlate.defaults();
    p.set_text("solver.dt_factor", "1.5").unwrap();
    let r = try_run(SceneKind::NotchedPlate, &p);
    let e = r.expect_err("dt above dt_c refused").to_string();
    assert!(
        e.contains("critical") && e.contains("allow_unstable_dt"),
        "{e}"
    );
    assert!(
        SceneKind::parse("three-point-bend")
            .unwrap_err()
            .to_string()
            .contains("three-point-bending")
    );
}

// The homogeneous plate is mirror-symmetric about its notch: the crack runs straight
// (|deflection| < 1°) with asymmetry index exactly 0 (SPEC §3), at half the paper's
// resolution and 3 MPa (below this model's branching load).
#[test]
fn homogeneous_plate_cracks_straight_and_symmetric() {
    let mut p = SceneKind::NotchedPlate.defaults();
    for (k, v) in [
        ("scene.resolution", "0.5"),
        ("load", "3e6"),
        ("loading.end_time", "80e-6"),
    ] {
        p.set_text(k, v).unwrap();
    }
    let mut obs = CrackObserver::new(0.4, 1e-6);
    let o = run(RunRequest {
        scene: SceneKind::NotchedPlate,
        params: &p,
        seed: HeterogeneitySeed {
            base_seed: 1,
            seed_index: 0,
        },
        snapshots: vec![],
        deadline: None,
        observer: Some(&mut obs as &mut dyn Observer),
    })
    .unwrap();
    let m = RunMetrics::of(&o, Some(&obs), 0.4);
    println!("{m:?}");
    assert!(
        m.crack_length.unwrap() > 0.005,
        "the crack must grow: {m:?}"
    );
    assert!(m.abs_deflection.unwrap() < 1.0, "{m:?}");
    assert_eq!(m.asymmetry_index, Some(0.0));
    assert_eq!(m.branch_count, Some(1));
    assert!(
        m.mean_crack_speed.unwrap() < m.rayleigh_speed.unwrap(),
        "{m:?}"
    );
}

// The crack threshold follows m (measure::crack_threshold): beside a straight crack between two
// rows a point has lost the bonds of the disc cap beyond Δx/2, 0.394 of its family at m = 3 and
// 0.447 at m = 6, so a fixed 0.4 found no crack at m = 3 (studies/convergence.toml, plate-m).
// The same plate at m = 3 and at m = 6 (Δx 0.5 mm, 4 MPa, 80 µs) must both show a crack run
// across most of the 50 mm ligament.
#[test]
fn a_crack_is_found_at_small_m_too() {
    let mut p = SceneKind::NotchedPlate.defaults();
    assert!((pdstudy::measure::crack_threshold(&p) - 0.4).abs() < 1e-15);
    p.set_text("scene.horizon_factor", "3").unwrap();
    let t3 = pdstudy::measure::crack_threshold(&p);
    // 0.4 × 0.3942/0.4470, the disc-cap fractions at h = 1/6 and 1/12.
    assert!((t3 - 0.4 * 0.39425 / 0.44699).abs() < 2e-4, "{t3}");
    for m in ["3", "6"] {
        let mut p = SceneKind::NotchedPlate.defaults();
        for (k, v) in [
            ("scene.resolution", "0.5"),
            ("scene.horizon_factor", m),
            ("load", "4e6"),
            ("loading.end_time", "80e-6"),
        ] {
            p.set_text(k, v).unwrap();
        }
        let o = try_run(SceneKind::NotchedPlate, &p).unwrap();
        let mt = RunMetrics::of(&o, None, pdstudy::measure::crack_threshold(&p));
        let len = mt.crack_length.unwrap();
        assert!(len > 0.03, "m = {m}: crack length {len}");
    }
}

// The quasi-static beam starts each increment up to the peak from the linear extrapolation of
// the last two equilibria (solver::adr). In the elastic range (10 increments of 2 µm, a fifth of
// the peak displacement, no bond breaks) the response is linear, so the secant stiffness F/d
// must be the same at every increment, and the same with and without extrapolation. With an
// ADR tolerance of 1e-5 both hold to 2e-3 (measured: below 4e-4 each); at the default 1e-3
// the forces scatter by up to 4 % without extrapolation, which is why the tolerance is
// tightened here. Extrapolation must also save most of the iterations (measured 5–10×).
#[test]
fn beam_extrapolation_reaches_the_same_elastic_equilibria_in_fewer_iterations() {
    let run = |extrapolate: &str| {
        go(
            SceneKind::ThreePointBending,
            &[
                ("scene.resolution", "0.25"),
                ("loading.max_displacement", "20e-6"),
                ("solver.adr_tolerance", "1e-5"),
                ("solver.adr_max_iterations", "200000"),
                ("solver.adr_extrapolate", extrapolate),
            ],
            vec![],
        )
    };
    let (with, without) = (run("true"), run("false"));
    assert_eq!(with.curve.len(), 10);
    // No bond broke: the range is elastic.
    let dmg = with
        .final_damage
        .as_ref()
        .expect("the beam keeps its final damage");
    assert!(dmg.load_damage.iter().all(|&x| x == 0.0));
    let k0 = with.curve[0].1 / with.curve[0].0;
    for ((d, f), (d2, f2)) in with.curve.iter().zip(&without.curve) {
        assert_eq!(d, d2);
        assert!(
            ((f / d) / k0 - 1.0).abs() < 2e-3,
            "secant at {d}: {} vs {k0}",
            f / d
        );
        assert!(
            (f / f2 - 1.0).abs() < 2e-3,
            "at {d}: {f} with, {f2} without"
        );
    }
    assert!(
        without.steps > 3 * with.steps,
        "{} iterations with extrapolation, {} without",
        with.steps,
        without.steps
    );
}

// The command line: a scene run writes its figures and summary, and bad input is a plain
// message with exit code 2, no backtrace.
#[test]
fn scene_command_writes_outputs_and_refuses_bad_input() {
    let exe = env!("CARGO_BIN_EXE_pdstudy");
    let dir = std::env::temp_dir().join(format!("pdstudy-scene-cli-{}", std::process::id()));
    let out = std::process::Command::new(exe)
        .args([
            "scene",
            "notched-plate",
            "--set",
            "scene.resolution=0.25",
            "--set",
            "load=2e6",
        ])
        .args([
            "--set",
            "loading.end_time=10e-6",
            "--snapshot",
            "final",
            "--vtk",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(
        out.status.success(),
        "{text} {}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(
        text.contains("steps") && text.contains("dt_c") && text.contains("energy error"),
        "{text}"
    );
    let names: Vec<String> = std::fs::read_dir(&dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    for prefix in ["damage_step", "ux_step", "fields_step", "summary.json"] {
        assert!(
            names.iter().any(|n| n.starts_with(prefix)),
            "{prefix} missing in {names:?}"
        );
    }
    // A second run into the same folder is refused unless asked to overwrite.
    let again = std::process::Command::new(exe)
        .args([
            "scene",
            "notched-plate",
            "--set",
            "scene.resolution=0.25",
            "--set",
            "loading.end_time=5e-6",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--overwrite"));
    let forced = std::process::Command::new(exe)
        .args([
            "scene",
            "notched-plate",
            "--set",
            "scene.resolution=0.25",
            "--set",
            "loading.end_time=5e-6",
            "--overwrite",
            "--out",
        ])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(forced.status.success());
    std::fs::remove_dir_all(&dir).ok();
    let bad = std::process::Command::new(exe)
        .args([
            "scene",
            "notched-plate",
            "--set",
            "material.youngs_modulus=-5",
        ])
        .env("RUST_BACKTRACE", "1")
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&bad.stderr);
    assert_eq!(bad.status.code(), Some(2), "{err}");
    assert!(
        err.contains("material.youngs_modulus") && !err.contains("backtrace"),
        "{err}"
    );
}
