//! Shards: a deterministic slice of a plan's runs (by run key), for cluster arrays.

/// Which slice of the plan this process runs: shard `index` of `count` (1-based).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Shard {
    /// 1-based index.
    pub index: u64,
    /// Number of shards.
    pub count: u64,
}

impl Shard {
    /// Parses `i/N`.
    pub fn parse(text: &str) -> Result<Shard, String> {
        let (a, b) = text
            .split_once('/')
            .ok_or_else(|| format!("`{text}` is not of the form i/N"))?;
        let index: u64 = a
            .trim()
            .parse()
            .map_err(|_| format!("`{a}` is not a shard number"))?;
        let count: u64 = b
            .trim()
            .parse()
            .map_err(|_| format!("`{b}` is not a shard count"))?;
        if count == 0 || index == 0 || index > count {
            return Err(format!("shard {index}/{count}: need 1 ≤ i ≤ N"));
        }
        Ok(Shard { index, count })
    }

    /// From Slurm's array variables, when set: i = ID − MIN + 1, N = COUNT.
    pub fn from_slurm(env: impl Fn(&str) -> Option<String>) -> Result<Option<Shard>, String> {
        let (Some(id), Some(count)) = (env("SLURM_ARRAY_TASK_ID"), env("SLURM_ARRAY_TASK_COUNT"))
        else {
            return Ok(None);
        };
        let min = env("SLURM_ARRAY_TASK_MIN").unwrap_or_else(|| "0".into());
        let p = |name: &str, v: &str| {
            v.trim()
                .parse::<u64>()
                .map_err(|_| format!("{name}={v} is not a number"))
        };
        let (id, count, min) = (
            p("SLURM_ARRAY_TASK_ID", &id)?,
            p("SLURM_ARRAY_TASK_COUNT", &count)?,
            p("SLURM_ARRAY_TASK_MIN", &min)?,
        );
        if id < min {
            return Err(format!(
                "SLURM_ARRAY_TASK_ID={id} is below SLURM_ARRAY_TASK_MIN={min}"
            ));
        }
        Shard::parse(&format!("{}/{}", id - min + 1, count)).map(Some)
    }

    /// `i/N`.
    pub fn label(&self) -> String {
        format!("{}/{}", self.index, self.count)
    }
}
