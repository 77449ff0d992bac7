//! The runner's progress as the command line shows it: an indicatif bar on a terminal; plain
//! periodic log lines otherwise (Slurm logs, where indicatif would draw nothing).

use indicatif::{ProgressBar, ProgressStyle};
use pdstudy::study::Progress;
use std::io::IsTerminal;
use std::sync::Mutex;
use std::time::{Duration, Instant};

/// The progress of one batch of runs.
struct Batch {
    bar: Option<ProgressBar>,
    total: u64,
    start: Instant,
    state: Mutex<(u64, u64, Instant)>,
    every: Duration,
}

/// Draws every batch the runner starts, one after the other.
#[derive(Default)]
pub struct Shown {
    batch: Mutex<Option<Batch>>,
}

impl Progress for Shown {
    fn started(&self, label: &str, total: u64) {
        *self.batch.lock().unwrap_or_else(|e| e.into_inner()) = Some(Batch::new(total, label));
    }

    fn finished(&self, failed: bool) {
        if let Some(b) = &*self.batch.lock().unwrap_or_else(|e| e.into_inner()) {
            b.done(failed);
        }
    }

    fn done(&self) {
        if let Some(b) = self.batch.lock().unwrap_or_else(|e| e.into_inner()).take() {
            b.finish();
        }
    }
}

impl Batch {
    fn new(total: u64, label: &str) -> Batch {
        let bar = std::io::stderr().is_terminal().then(|| {
            let b = ProgressBar::new(total);
            b.set_style(
                ProgressStyle::with_template(
                    "{prefix} [{bar:30}] {pos}/{len} runs, {msg} failed, {elapsed_precise} elapsed, ETA {eta_precise}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar())
                .progress_chars("=> "),
            );
            b.set_prefix(label.to_string());
            b.set_message("0");
            b
        });
        if bar.is_none() {
            eprintln!("{label}: {total} runs to do");
        }
        Batch {
            bar,
            total,
            start: Instant::now(),
            state: Mutex::new((0, 0, Instant::now())),
            every: Duration::from_secs(30),
        }
    }

    fn done(&self, failed: bool) {
        let mut s = self.state.lock().unwrap_or_else(|e| e.into_inner());
        s.0 += 1;
        if failed {
            s.1 += 1;
        }
        match &self.bar {
            Some(b) => {
                b.set_message(s.1.to_string());
                b.inc(1);
            }
            None => {
                if s.2.elapsed() >= self.every || s.0 == self.total {
                    s.2 = Instant::now();
                    let el = self.start.elapsed().as_secs_f64();
                    let eta = if s.0 > 0 {
                        el / s.0 as f64 * (self.total - s.0) as f64
                    } else {
                        0.0
                    };
                    eprintln!(
                        "progress: {}/{} runs, {} failed, {:.0} s elapsed, ETA {:.0} s",
                        s.0, self.total, s.1, el, eta
                    );
                }
            }
        }
    }

    fn finish(&self) {
        if let Some(b) = &self.bar {
            b.finish();
        }
    }
}
