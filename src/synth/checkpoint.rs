//! Checkpoints of a synthesis (`regusc synth --checkpoint FILE`, `--resume FILE`): the whole
//! state of the search between two rollouts — the round, its search seeds, the tree, the
//! completed sketches' rewards, the best and elite programs, the random generator, the counters,
//! the rounds so far — so that a search stopped (Ctrl-C, SIGTERM, a crash, a killed machine) goes
//! on from the last rollout it finished, to the program an uninterrupted run finds.
//!
//! The completer's queue lives inside one rollout and is not kept: the rollout that was running
//! when the search stopped runs again from its start. Every float is kept as its bits, so a
//! resumed search compares exactly the numbers the first one did. Files are written whole to a
//! temporary file beside the target and renamed over it: a crash while writing leaves the last
//! checkpoint as it was.

use super::complete::Counters;
use super::mcts::{Node, Sk};
use super::prog::{Lit, Stmt};
use super::Synthesis;
use rand_chacha::ChaCha8Rng;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// The format's version; a checkpoint of another version is refused.
pub const VERSION: u32 = 1;

/// `f64` as its bits (`serde(with = "bits")`): exact, and ±∞ (an empty maximum) survive JSON.
pub mod bits {
    use serde::{Deserialize, Deserializer, Serializer};

    pub fn serialize<S: Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_u64(v.to_bits())
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
        Ok(f64::from_bits(u64::deserialize(d)?))
    }
}

/// `Option<f64>` as its bits.
pub mod bits_opt {
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
        v.map(f64::to_bits).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
        Ok(Option::<u64>::deserialize(d)?.map(f64::from_bits))
    }
}

/// A float kept as its bits, inside tuples and lists.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct F(#[serde(with = "bits")] pub f64);

/// Where and how often a synthesis writes its checkpoints.
#[derive(Clone, Debug)]
pub struct Checkpointing {
    pub path: PathBuf,
    /// At most one write per this much time while the search runs (the last state is always
    /// written when the search ends, however it ends).
    pub every: Duration,
    /// What the search was asked, as its caller describes it (`regusc synth`: its arguments);
    /// kept in the file for `--resume`.
    pub settings: serde_json::Value,
}

/// The state of a synthesis between two rollouts.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Checkpoint {
    pub version: u32,
    /// [`Checkpointing::settings`].
    pub settings: serde_json::Value,
    /// The round under way, from 0.
    pub round: usize,
    pub search_seeds: Vec<u64>,
    /// The program kept so far (the best on held-out seeds of the rounds before), unwidened.
    pub kept: Option<Vec<Stmt>>,
    /// The sketch that solved the round before.
    pub solved_by: Option<Vec<Sk>>,
    /// The result as far as it goes: the rounds before, the rollouts so far.
    pub result: Synthesis,
    pub counters: Counters,
    /// Wall-clock time spent before this checkpoint (a resumed search counts on from it).
    pub elapsed: Duration,
    pub rng: ChaCha8Rng,
    /// The tree search of the round under way (`None`: the round has not started).
    pub search: Option<SearchState>,
}

/// The tree search of one round between two rollouts.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct SearchState {
    // Checkpoints are taken after the last round's sketch was completed (`Config::keep_sketch`):
    // a resumed round does not complete it again.
    pub nodes: Vec<Node>,
    pub conditions: Vec<(Lit, F)>,
    /// The completed sketches and their rewards, in the order they were completed.
    pub cache: Vec<(Vec<Sk>, F)>,
    /// enum-s+prog's queue of sketches.
    pub by_size: Vec<Vec<Sk>>,
    /// Deepening: each deepened sketch's last pops factor, and the fresh completions since the
    /// best reward last rose.
    #[serde(default)]
    pub deepened: Vec<(Vec<Sk>, u32)>,
    #[serde(default)]
    pub stale: usize,
    pub rollouts: usize,
    pub guard: usize,
    pub best: F,
    pub best_program: Option<Vec<Stmt>>,
    pub elite_capacity: usize,
    pub elite: Vec<(F, Vec<Stmt>)>,
}

/// Why a checkpoint cannot be read.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    #[error("cannot read `{path}`: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    #[error("`{path}` is not a regusc checkpoint: {message}")]
    Format { path: String, message: String },
    #[error("`{path}` is a checkpoint of format {found}; this regusc reads format {VERSION}")]
    Version { path: String, found: u32 },
}

/// Write `cp` to `path` atomically: to a temporary file beside it, synced, then renamed over it.
pub fn save(path: &Path, cp: &Checkpoint) -> std::io::Result<()> {
    let text = serde_json::to_vec(cp).map_err(std::io::Error::other)?;
    write_atomically(path, &text)
}

/// Write `bytes` to `path` through a temporary file beside it and a rename, so that `path` holds
/// either its old contents or the new ones, whole.
pub fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    use std::io::Write;
    let name = path
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_else(|| "checkpoint".to_string());
    let tmp = path.with_file_name(format!(".{name}.tmp{}", std::process::id()));
    let result = (|| {
        let mut f = std::fs::File::create(&tmp)?;
        f.write_all(bytes)?;
        f.sync_all()?;
        std::fs::rename(&tmp, path)
    })();
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

/// Remove the temporary files of [`write_atomically`] beside `path` whose writer is gone: a
/// search killed (SIGKILL) between creating one and renaming it over `path` leaves it behind.
/// Where the process table cannot be read (no `/proc`), nothing is removed.
pub fn remove_stale_temporaries(path: &Path) {
    let proc = Path::new("/proc");
    if !proc.join("self").exists() {
        return;
    }
    let Some(name) = path.file_name().map(|n| n.to_string_lossy().into_owned()) else {
        return;
    };
    let prefix = format!(".{name}.tmp");
    let dir = match path.parent() {
        Some(d) if !d.as_os_str().is_empty() => d,
        _ => Path::new("."),
    };
    let Ok(entries) = std::fs::read_dir(dir) else {
        return;
    };
    for entry in entries.flatten() {
        let file = entry.file_name().to_string_lossy().into_owned();
        let Some(pid) = file
            .strip_prefix(&prefix)
            .and_then(|p| p.parse::<u32>().ok())
        else {
            continue;
        };
        if pid != std::process::id() && !proc.join(pid.to_string()).exists() {
            let _ = std::fs::remove_file(entry.path());
        }
    }
}

/// Read a checkpoint written by [`save`].
pub fn load(path: &Path) -> Result<Checkpoint, Error> {
    let shown = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|source| Error::Io {
        path: shown.clone(),
        source,
    })?;
    // The version first, so that another format says so instead of failing on a field.
    let v: serde_json::Value = serde_json::from_slice(&bytes).map_err(|e| Error::Format {
        path: shown.clone(),
        message: e.to_string(),
    })?;
    match v.get("version").and_then(serde_json::Value::as_u64) {
        Some(n) if n == u64::from(VERSION) => {}
        Some(n) => {
            return Err(Error::Version {
                path: shown,
                found: u32::try_from(n).unwrap_or(u32::MAX),
            })
        }
        None => {
            return Err(Error::Format {
                path: shown,
                message: "no format version".to_string(),
            })
        }
    }
    serde_json::from_value(v).map_err(|e| Error::Format {
        path: shown,
        message: e.to_string(),
    })
}

/// Writes the checkpoints of one synthesis: the newest state is kept in memory, written when
/// `every` has passed since the last write, and always by [`Writer::finish`].
pub struct Writer {
    cfg: Checkpointing,
    last: Option<std::time::Instant>,
    pending: Option<Checkpoint>,
    /// The first write that failed.
    pub error: Option<String>,
}

impl Writer {
    pub fn new(cfg: Checkpointing) -> Writer {
        Writer {
            cfg,
            last: None,
            pending: None,
            error: None,
        }
    }

    pub fn settings(&self) -> &serde_json::Value {
        &self.cfg.settings
    }

    /// A new state: written now if the last write is old enough, else kept for later.
    pub fn offer(&mut self, cp: Checkpoint) {
        let due = self.last.is_none_or(|t| t.elapsed() >= self.cfg.every);
        self.pending = Some(cp);
        if due {
            self.flush();
        }
    }

    /// Write the newest state not written yet. The first write also removes what a search
    /// killed while writing this checkpoint left beside it ([`remove_stale_temporaries`]).
    pub fn flush(&mut self) {
        if let Some(cp) = self.pending.take() {
            if self.last.is_none() {
                remove_stale_temporaries(&self.cfg.path);
            }
            self.last = Some(std::time::Instant::now());
            if let Err(e) = save(&self.cfg.path, &cp) {
                self.error
                    .get_or_insert_with(|| format!("{}: {e}", self.cfg.path.display()));
            }
        }
    }

    /// The search is over: write what is left.
    pub fn finish(mut self) -> Option<String> {
        self.flush();
        self.error
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A temporary file of a writer that is gone is removed; this process's own, another
    /// checkpoint's and the checkpoint itself stay.
    #[test]
    fn a_killed_writers_temporary_file_is_removed_and_nothing_else() {
        if !Path::new("/proc/self").exists() {
            return;
        }
        let dir = std::env::temp_dir().join(format!("regusc-stale-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).expect("scratch dir");
        let path = dir.join("cp.json");
        // No process has this id: it is above Linux's largest pid.
        let gone = dir.join(".cp.json.tmp4000000000");
        let own = dir.join(format!(".cp.json.tmp{}", std::process::id()));
        let other = dir.join(".other.json.tmp4000000000");
        for f in [&path, &gone, &own, &other] {
            std::fs::write(f, b"{}").expect("write");
        }
        remove_stale_temporaries(&path);
        let left = |f: &Path| f.exists();
        assert!(!left(&gone));
        assert!(left(&own) && left(&other) && left(&path));
        let _ = std::fs::remove_dir_all(&dir);
    }
}
