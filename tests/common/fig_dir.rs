//! Where figure tests write: `PDSTUDY_FIG_DIR/<name>` when set (kept, to look at), else a
//! temporary folder removed when the test ends.

use std::path::PathBuf;

/// A figure folder; removed on drop when it is temporary.
pub struct Dir(PathBuf, bool);

impl Dir {
    /// `kind` names the test file in the temporary folder's name, `name` the test.
    pub fn new(kind: &str, name: &str) -> Self {
        match std::env::var_os("PDSTUDY_FIG_DIR") {
            Some(d) => {
                let p = PathBuf::from(d).join(name);
                std::fs::create_dir_all(&p).expect("create figure dir");
                Dir(p, false)
            }
            None => {
                let p = std::env::temp_dir()
                    .join(format!("pdstudy-{kind}-{name}-{}", std::process::id()));
                let _ = std::fs::remove_dir_all(&p);
                std::fs::create_dir_all(&p).expect("create temp dir");
                Dir(p, true)
            }
        }
    }

    /// A file in the folder.
    pub fn path(&self, f: &str) -> PathBuf {
        self.0.join(f)
    }
}

impl Drop for Dir {
    fn drop(&mut self) {
        if self.1 {
            let _ = std::fs::remove_dir_all(&self.0);
        }
    }
}
