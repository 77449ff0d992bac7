//! Running a suite: every case's runs through one pool and one progress report, stored per case,
//! and read back per case.

use crate::record::{Store, StoreError};
use crate::study::exec::{RunError, execute, to_do};
use crate::study::physics::{OtherPhysics, PhysicsCheck, drop_other_physics};
use crate::study::progress::Progress;
use crate::study::suite::{CaseResult, Suite};
use crate::study::{Plan, PlannedRun, StudyFile, records};
use rayon::prelude::*;

impl Suite {
    /// Runs everything not stored yet (one pool, one progress report); returns (ran, not ok).
    /// Stored runs of other physics are refused (before anything runs), rerun or kept, as
    /// `physics` says.
    pub fn execute(
        &self,
        physics: OtherPhysics,
        progress: &dyn Progress,
    ) -> Result<(usize, usize), RunError> {
        let mut todo: Vec<(&Store, &StudyFile, &Plan, &PlannedRun)> = Vec::new();
        let mut stores = Vec::new();
        for case in &self.cases {
            if let Ok((study, _)) = &case.planned {
                stores.push(Store::open(&study.output)?);
            }
        }
        let mut next = stores.iter();
        for case in &self.cases {
            if let Ok((study, plan)) = &case.planned {
                let store = next.next().expect("one store per planned case");
                let (mut done, _) = store.all();
                match physics {
                    OtherPhysics::Refuse => {
                        let folder = study.output.display().to_string();
                        let check = PhysicsCheck::of(plan, &done, &folder);
                        if check.other > 0 {
                            return Err(RunError::OtherPhysics(check));
                        }
                    }
                    OtherPhysics::Rerun => drop_other_physics(&mut done),
                    OtherPhysics::Keep => {}
                }
                for run in to_do(&plan.runs, &done) {
                    todo.push((store, study, plan, run));
                }
            }
        }
        progress.started(&self.name, todo.len() as u64);
        let results: Vec<Result<bool, StoreError>> = todo
            .par_iter()
            .map(|(store, study, plan, run)| {
                let rec = execute(study, plan, run, None, None);
                let bad = !rec.is_ok();
                progress.finished(bad);
                store.put(&rec).map(|()| bad)
            })
            .collect();
        progress.done();
        let mut failed = 0;
        for r in results {
            failed += usize::from(r.map_err(RunError::Store)?);
        }
        Ok((todo.len(), failed))
    }

    /// Each case with its stored runs, in plan order.
    pub fn results(&self) -> Result<Vec<CaseResult<'_>>, StoreError> {
        let mut out = Vec::new();
        for case in &self.cases {
            let records = match &case.planned {
                Ok((study, plan)) => {
                    let store = Store::open(&study.output)?;
                    let (recs, _) = records(plan, &store);
                    recs.into_iter().flatten().collect()
                }
                Err(_) => Vec::new(),
            };
            out.push(CaseResult { case, records });
        }
        Ok(out)
    }
}
