//! The instruction set the force loop (`force.rs`) and the quasi-static sweeps
//! (`quasi_static/kernel.rs`) run on, and the proof that this CPU has it.
//!
//! # Soundness
//! A kernel compiled with `#[target_feature(enable = ...)]` is undefined behaviour on a CPU
//! without one of those features. Each SIMD instruction set has one feature list below
//! ([`AVX512_FEATURES`], [`AVX2_FEATURES`]), and its detection is generated from the same list,
//! so the two cannot drift; the kernels' attributes must name exactly that list (the test at the
//! end of this file reads every source file with such an attribute and fails otherwise). An
//! [`Isa`] of a SIMD level can only be obtained from that detection (its field is private):
//! safe code can choose a kernel only among those this CPU runs.
//!
//! # The cap `PDSTUDY_ISA`
//! `PDSTUDY_ISA` = `avx512` | `avx2` | `portable` caps what the process selects
//! ([`Isa::selected`], used by every new `PdSystem`), so that `PDSTUDY_ISA=avx2 cargo test`
//! runs the whole suite on the AVX2 kernels. [`Isa::from_env`] validates it: a word that is not
//! an instruction set, or one this CPU lacks, is an [`IsaEnvError`]. The binary calls it at
//! start and refuses such a value (exit 2). Code that cannot return the error
//! ([`Isa::selected`], inside `PdSystem::new`) falls back instead: to the best instruction set
//! at or below the requested one, and to the portable loop for a word it does not know (the
//! only one below every request). That fallback is only reached where nothing validated the
//! variable first: the binary has, and the suite has a test that fails on a bad value
//! (`tests/isa.rs`).
//!
//! # Why the three give the same bits
//! The kernels are one generic scalar loop (`band_forces_impl`, `band_sweep_impl`), compiled
//! three times with different features and vectorised by LLVM; there are no SIMD intrinsics.
//! LLVM vectorises only what keeps every lane's IEEE-754 result: it never reassociates a
//! floating-point sum (no fast-math), so the one horizontal sum (the sweeps' elastic energy,
//! `acc.iter().sum()`) stays a sequential fold on every ISA; the per-row `broke |= ...`
//! reductions are on booleans. Rust never contracts a·b + c into a fused multiply-add, and the
//! fused ones the fast loop writes (`f64::mul_add`) are one rounding whether they become an FMA
//! instruction (AVX2, AVX-512) or a call to the runtime's `fma` (portable: compiler-builtins'
//! correctly rounded one, which uses the instruction where the CPU has it); √, ÷ and f64 → f32
//! conversions are correctly rounded on every ISA; `max(0.0)` only ever sees +0.0 among the
//! zeros (1 − x is never −0.0 in round-to-nearest). So AVX-512, AVX2 and the portable loop
//! give bit-identical results, for both force loops and every sweep; the tests (`isa_tests.rs`,
//! `quasi_static/kernel_isa_tests.rs`, `tests/isa.rs`) compare them bit for bit.

use std::ffi::OsStr;
use std::sync::OnceLock;

/// The environment variable that caps the instruction set of the process.
pub const ISA_VAR: &str = "PDSTUDY_ISA";

/// Declares the feature list of one instruction set and, from the same tokens, the function
/// that lists the features of it this CPU lacks.
macro_rules! feature_set {
    ($(#[$doc:meta])* $list:ident, $lacking:ident: [$($f:tt),+ $(,)?]) => {
        $(#[$doc])*
        pub const $list: &[&str] = &[$($f),+];

        /// The features of the list this CPU lacks (all of them off x86-64).
        fn $lacking() -> Vec<&'static str> {
            #[cfg(target_arch = "x86_64")]
            {
                let mut lacking = Vec::new();
                $(
                    if !std::is_x86_feature_detected!($f) {
                        lacking.push($f);
                    }
                )+
                lacking
            }
            #[cfg(not(target_arch = "x86_64"))]
            {
                $list.to_vec()
            }
        }
    };
}

feature_set!(
    /// What the AVX-512 kernels enable (`band_forces_avx512`, `band_sweep_avx512`): AVX-512
    /// F, BW, DQ and VL, and the AVX2, FMA and BMI2 the compiler then also uses.
    AVX512_FEATURES,
    lacking_avx512: ["avx512f", "avx512bw", "avx512dq", "avx512vl", "avx2", "fma", "bmi2"]
);

feature_set!(
    /// What the AVX2 kernels enable (`band_forces_avx2`, `band_sweep_avx2`).
    AVX2_FEATURES,
    lacking_avx2: ["avx2", "fma", "bmi2"]
);

/// The instruction sets, in increasing order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub(crate) enum Level {
    /// Whatever the target compiles to (x86-64: SSE2).
    Portable,
    /// [`AVX2_FEATURES`].
    Avx2,
    /// [`AVX512_FEATURES`].
    Avx512,
}

impl Level {
    const ALL: [Level; 3] = [Level::Avx512, Level::Avx2, Level::Portable];

    fn name(self) -> &'static str {
        match self {
            Level::Avx512 => "avx512",
            Level::Avx2 => "avx2",
            Level::Portable => "portable",
        }
    }

    /// The features of this level the CPU lacks.
    fn lacking(self) -> Vec<&'static str> {
        match self {
            Level::Avx512 => lacking_avx512(),
            Level::Avx2 => lacking_avx2(),
            Level::Portable => Vec::new(),
        }
    }
}

/// An instruction set of the force loop and the quasi-static sweeps that this CPU has: a SIMD
/// value exists only if detection saw every feature its kernels enable.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub struct Isa(Level);

impl Isa {
    /// The names of [`Isa::name`] (and of `PDSTUDY_ISA`), best first.
    pub const NAMES: [&'static str; 3] = ["avx512", "avx2", "portable"];

    /// The portable loop: runs everywhere.
    pub const fn portable() -> Isa {
        Isa(Level::Portable)
    }

    /// The AVX2 kernels, if this CPU has every feature of [`AVX2_FEATURES`].
    pub fn avx2() -> Option<Isa> {
        Isa::detect(Level::Avx2)
    }

    /// The AVX-512 kernels, if this CPU has every feature of [`AVX512_FEATURES`].
    pub fn avx512() -> Option<Isa> {
        Isa::detect(Level::Avx512)
    }

    fn detect(level: Level) -> Option<Isa> {
        level.lacking().is_empty().then_some(Isa(level))
    }

    /// The best instruction set of this CPU (whatever `PDSTUDY_ISA` says).
    pub fn best() -> Isa {
        Isa::available()[0]
    }

    /// Every instruction set this CPU has, best first (the portable loop last).
    pub fn available() -> Vec<Isa> {
        Level::ALL.into_iter().filter_map(Isa::detect).collect()
    }

    /// What the process runs on: [`Isa::best`], capped by `PDSTUDY_ISA` when it is set. Read
    /// once per process. A value [`Isa::from_env`] refuses falls back to the best instruction
    /// set at or below the requested one, or to the portable loop for an unknown word: callers
    /// that can report errors validate the variable first (the binary does, at start).
    pub fn selected() -> Isa {
        static SELECTED: OnceLock<Isa> = OnceLock::new();
        *SELECTED.get_or_init(|| {
            let value = std::env::var_os(ISA_VAR);
            Isa(select(value.as_deref(), Level::lacking))
        })
    }

    /// `PDSTUDY_ISA`, validated: None when unset, else the instruction set it names, or an
    /// error when it names none or one this CPU lacks.
    pub fn from_env() -> Result<Option<Isa>, IsaEnvError> {
        match std::env::var_os(ISA_VAR) {
            None => Ok(None),
            Some(v) => requested(&v, Level::lacking).map(|l| Some(Isa(l))),
        }
    }

    /// A value of `PDSTUDY_ISA`, validated as [`Isa::from_env`] does.
    pub fn check(value: &str) -> Result<Isa, IsaEnvError> {
        requested(OsStr::new(value), Level::lacking).map(Isa)
    }

    /// Its name in reports and in `PDSTUDY_ISA`.
    pub fn name(self) -> &'static str {
        self.0.name()
    }

    pub(crate) fn level(self) -> Level {
        self.0
    }
}

/// Why a value of `PDSTUDY_ISA` was refused.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("{ISA_VAR}={value:?}: {reason}")]
pub struct IsaEnvError {
    /// The value as set (lossy where it is not Unicode).
    pub value: String,
    /// Why it was refused.
    pub reason: IsaEnvReason,
}

/// The reason of an [`IsaEnvError`].
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum IsaEnvReason {
    /// Not the name of an instruction set.
    #[error("not one of avx512, avx2, portable")]
    Unknown,
    /// This CPU lacks features that instruction set's kernels enable.
    #[error(
        "this CPU lacks {}, which the {isa} kernels need (the best it runs is {best})",
        .missing.join(", ")
    )]
    Lacks {
        /// The instruction set asked for.
        isa: &'static str,
        /// The features this CPU lacks.
        missing: Vec<&'static str>,
        /// The best instruction set this CPU has.
        best: &'static str,
    },
}

/// The level a value of `PDSTUDY_ISA` asks for, if this CPU has it (`lacking`: the features of
/// a level the CPU lacks).
fn requested(
    value: &OsStr,
    lacking: impl Fn(Level) -> Vec<&'static str>,
) -> Result<Level, IsaEnvError> {
    let text = value.to_string_lossy().into_owned();
    let Some(level) = Level::ALL
        .into_iter()
        .find(|l| Some(l.name()) == value.to_str())
    else {
        return Err(IsaEnvError {
            value: text,
            reason: IsaEnvReason::Unknown,
        });
    };
    let missing = lacking(level);
    if missing.is_empty() {
        return Ok(level);
    }
    let best = Level::ALL
        .into_iter()
        .find(|l| lacking(*l).is_empty())
        .unwrap_or(Level::Portable);
    Err(IsaEnvError {
        value: text,
        reason: IsaEnvReason::Lacks {
            isa: level.name(),
            missing,
            best: best.name(),
        },
    })
}

/// The level the process runs on for `PDSTUDY_ISA` = `value`: the best the CPU has at or below
/// the requested one, the portable loop for an unknown word.
fn select(value: Option<&OsStr>, lacking: impl Fn(Level) -> Vec<&'static str>) -> Level {
    let cap = match value {
        None => Level::Avx512,
        Some(v) => match Level::ALL
            .into_iter()
            .find(|l| Some(l.name()) == v.to_str())
        {
            Some(l) => l,
            None => Level::Portable,
        },
    };
    Level::ALL
        .into_iter()
        .find(|l| *l <= cap && lacking(*l).is_empty())
        .unwrap_or(Level::Portable)
}

/// Every instruction set of this CPU, best first, printing why each other one is skipped (the
/// cross-ISA tests compare them all).
#[cfg(test)]
pub(crate) fn each_for_tests() -> Vec<Isa> {
    let mut out = Vec::new();
    for name in Isa::NAMES {
        match Isa::check(name) {
            Ok(isa) => out.push(isa),
            Err(e) => println!("{name} skipped: {}", e.reason),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::BTreeSet;
    use std::path::{Path, PathBuf};

    /// Every source file with a target-feature attribute, and whether its items must enable
    /// exactly their instruction set's list (the solver's kernels) or may enable a part of it
    /// (the `limits` bench's asm probes, which need AVX-512 F, BW, DQ and VL only and are
    /// guarded by [`Isa::avx512`]); `None`: the instruction set is the suffix of the function's
    /// name, else it is the given one.
    const SOURCES: [(&str, &str, bool, Option<Level>); 3] = [
        ("src/solver/force.rs", include_str!("force.rs"), true, None),
        (
            "src/solver/quasi_static/kernel.rs",
            include_str!("quasi_static/kernel.rs"),
            true,
            None,
        ),
        (
            "benches/limits.rs",
            include_str!("../../benches/limits.rs"),
            false,
            Some(Level::Avx512),
        ),
    ];

    /// The start of the attribute, written so that this file does not contain it.
    const ATTRIBUTE: &str = concat!("#[target_", "feature(enable = \"");

    fn features(level: Level) -> BTreeSet<&'static str> {
        match level {
            Level::Avx512 => AVX512_FEATURES.iter().copied().collect(),
            Level::Avx2 => AVX2_FEATURES.iter().copied().collect(),
            Level::Portable => BTreeSet::new(),
        }
    }

    /// (line, enabled features, name of the function) of each attribute of `src`.
    fn kernels(src: &str) -> Vec<(usize, BTreeSet<String>, String)> {
        let lines: Vec<&str> = src.lines().collect();
        let mut out = Vec::new();
        for (n, line) in lines.iter().enumerate() {
            let Some(rest) = line.trim_start().strip_prefix(ATTRIBUTE) else {
                continue;
            };
            let list = rest.split('"').next().unwrap_or("");
            let enabled = list.split(',').map(|f| f.trim().to_string()).collect();
            let name = lines[n + 1..]
                .iter()
                .find_map(|l| {
                    let (_, after) = l.split_once("fn ")?;
                    let end = after.find(['<', '(']).unwrap_or(after.len());
                    Some(after[..end].trim().to_string())
                })
                .unwrap_or_default();
            out.push((n + 1, enabled, name));
        }
        out
    }

    fn rust_files(dir: &Path, out: &mut Vec<PathBuf>) {
        let Ok(entries) = std::fs::read_dir(dir) else {
            return;
        };
        for e in entries.flatten() {
            let p = e.path();
            if p.is_dir() {
                rust_files(&p, out);
            } else if p.extension().is_some_and(|x| x == "rs") {
                out.push(p);
            }
        }
    }

    // The soundness of the dispatch: a kernel enabling a feature its instruction set's
    // detection does not check would run on CPUs without it.
    #[test]
    fn every_kernel_enables_exactly_what_its_detection_checks() {
        let mut found = 0;
        for (path, src, exact, fixed) in SOURCES {
            let ks = kernels(src);
            assert!(!ks.is_empty(), "{path}: no target-feature attribute found");
            for (line, enabled, name) in ks {
                let level = match fixed {
                    Some(l) => l,
                    None if name.ends_with("_avx512") => Level::Avx512,
                    None if name.ends_with("_avx2") => Level::Avx2,
                    None => panic!(
                        "{path}:{line}: `{name}` does not end in _avx512 or _avx2, so its \
                         instruction set and detection are unknown"
                    ),
                };
                let checked = features(level);
                let unchecked: Vec<&String> = enabled
                    .iter()
                    .filter(|f| !checked.contains(f.as_str()))
                    .collect();
                assert!(
                    unchecked.is_empty(),
                    "{path}:{line}: `{name}` enables {unchecked:?}, which the {} detection does \
                     not check",
                    level.name()
                );
                if exact {
                    let enabled: BTreeSet<&str> = enabled.iter().map(|s| s.as_str()).collect();
                    assert_eq!(
                        enabled,
                        checked,
                        "{path}:{line}: `{name}` must enable exactly the {} list",
                        level.name()
                    );
                }
                found += 1;
            }
        }
        // Two kernels (AVX-512, AVX2) in each solver file, the bench's probe macro.
        assert_eq!(found, 5, "target-feature attributes found");
    }

    // A new file with a target-feature attribute must be added to `SOURCES` (and so checked).
    #[test]
    fn every_file_with_a_target_feature_attribute_is_checked() {
        let root = Path::new(env!("CARGO_MANIFEST_DIR"));
        let mut files = Vec::new();
        for dir in ["src", "benches", "tests"] {
            rust_files(&root.join(dir), &mut files);
        }
        assert!(files.len() > 50, "{} source files found", files.len());
        let listed: Vec<&str> = SOURCES.iter().map(|s| s.0).collect();
        for f in files {
            let src = std::fs::read_to_string(&f).unwrap();
            let rel = f
                .strip_prefix(root)
                .unwrap()
                .to_string_lossy()
                .replace('\\', "/");
            if src.lines().any(|l| l.trim_start().starts_with(ATTRIBUTE)) {
                assert!(
                    listed.contains(&rel.as_str()),
                    "{rel}: not in isa::tests::SOURCES"
                );
            }
        }
    }

    /// A CPU with AVX2 but not AVX-512 (`lacking` of [`requested`] and [`select`]).
    fn avx2_only(l: Level) -> Vec<&'static str> {
        match l {
            Level::Avx512 => vec!["avx512dq", "avx512vl"],
            _ => Vec::new(),
        }
    }

    #[test]
    fn values_of_the_variable_are_validated() {
        let ok = |v: &str| requested(OsStr::new(v), avx2_only);
        assert_eq!(ok("avx2"), Ok(Level::Avx2));
        assert_eq!(ok("portable"), Ok(Level::Portable));
        let e = ok("avx512").unwrap_err();
        assert_eq!(
            e.reason,
            IsaEnvReason::Lacks {
                isa: "avx512",
                missing: vec!["avx512dq", "avx512vl"],
                best: "avx2"
            }
        );
        assert_eq!(
            e.to_string(),
            "PDSTUDY_ISA=\"avx512\": this CPU lacks avx512dq, avx512vl, which the avx512 kernels \
             need (the best it runs is avx2)"
        );
        for bad in ["", "AVX2", "avx", "sse2", " avx2"] {
            let e = ok(bad).unwrap_err();
            assert_eq!((e.value.as_str(), &e.reason), (bad, &IsaEnvReason::Unknown));
        }
        // This CPU: each available instruction set validates to itself.
        for isa in Isa::available() {
            assert_eq!(Isa::check(isa.name()), Ok(isa));
        }
    }

    #[test]
    fn selection_is_the_best_at_or_below_the_cap() {
        let sel = |v: Option<&str>| select(v.map(OsStr::new), avx2_only);
        assert_eq!(sel(None), Level::Avx2);
        assert_eq!(sel(Some("avx512")), Level::Avx2, "lacking: the best below");
        assert_eq!(sel(Some("avx2")), Level::Avx2);
        assert_eq!(sel(Some("portable")), Level::Portable);
        assert_eq!(
            sel(Some("avx3")),
            Level::Portable,
            "unknown: the portable loop"
        );
        let all = |_: Level| Vec::new();
        assert_eq!(select(None, all), Level::Avx512);
        assert_eq!(select(Some(OsStr::new("avx2")), all), Level::Avx2);
        let none = |l: Level| match l {
            Level::Portable => Vec::new(),
            _ => vec!["avx2"],
        };
        assert_eq!(select(None, none), Level::Portable);
    }

    // On this CPU: what the detection says, and the process's selection under PDSTUDY_ISA
    // (a bad value fails here, so a misspelt cap cannot silently run the suite on another ISA).
    #[test]
    fn this_cpu_and_this_process() {
        let avail = Isa::available();
        println!(
            "available: {:?}; selected: {}",
            avail.iter().map(|i| i.name()).collect::<Vec<_>>(),
            Isa::selected().name()
        );
        assert_eq!(avail.last(), Some(&Isa::portable()));
        assert_eq!(Isa::avx512().is_some(), lacking_avx512().is_empty());
        assert_eq!(Isa::avx2().is_some(), lacking_avx2().is_empty());
        let cap = Isa::from_env().unwrap_or_else(|e| panic!("{e}"));
        assert_eq!(Isa::selected(), cap.unwrap_or(Isa::best()));
    }
}
