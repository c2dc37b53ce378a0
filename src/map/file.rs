//! The map file: one YAML per shard, holding the map's spec and hash, which shard it is,
//! the rows done so far, their `cells:` and `basins:`. A whole map is the one shard of
//! one, so a merged map and a map computed in one piece are the same file, byte for byte.
//!
//! The merge takes every `*.yaml` of a folder as a shard and refuses, naming the files:
//! one that is not a map file, one of another map (another hash, or another shard count),
//! two that are the same shard, a shard that is missing, and a shard not finished.

use super::run::RowResult;
use super::{Basin, Cell, MapError, MapSpec, ShardId};
use crate::sweep::Direction;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// The version of the map file's layout.
pub const MAP_VERSION: u32 = 1;

/// One shard's file (or a whole map's).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct MapFile {
    pub version: u32,
    /// [`MapSpec::hash`] of `map`: the merge compares it between shards.
    pub map_hash: String,
    pub shard: ShardId,
    pub map: MapSpec,
    /// The rows this file holds, ascending.
    pub rows_done: Vec<usize>,
    /// By row, column, then up before down.
    pub cells: Vec<Cell>,
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub basins: Vec<Basin>,
}

fn file_error(path: &Path, message: impl Into<String>) -> MapError {
    MapError::File {
        file: path.display().to_string(),
        message: message.into(),
    }
}

impl MapFile {
    /// An empty file of `shard` of the map.
    pub fn new(spec: &MapSpec, shard: ShardId) -> MapFile {
        MapFile {
            version: MAP_VERSION,
            map_hash: spec.hash(),
            shard,
            map: spec.clone(),
            rows_done: Vec::new(),
            cells: Vec::new(),
            basins: Vec::new(),
        }
    }

    /// The file at `path` to go on with (empty when there is none). One of another map or
    /// shard is refused: it is never overwritten.
    pub fn resume(path: &Path, spec: &MapSpec, shard: ShardId) -> Result<MapFile, MapError> {
        if !path.exists() {
            return Ok(MapFile::new(spec, shard));
        }
        let f = load(path)?;
        if f.map_hash != spec.hash() || f.map != *spec {
            return Err(file_error(
                path,
                format!(
                    "holds another map (hash {}, this one {}): remove it or give another --yaml",
                    f.map_hash,
                    spec.hash()
                ),
            ));
        }
        if f.shard != shard {
            return Err(file_error(
                path,
                format!(
                    "holds shard {} of {}, not shard {} of {}",
                    f.shard.index, f.shard.count, shard.index, shard.count
                ),
            ));
        }
        Ok(f)
    }

    /// The shard's rows not in the file yet.
    pub fn rows_left(&self) -> Vec<usize> {
        self.shard
            .rows(self.map.values.count)
            .into_iter()
            .filter(|r| !self.rows_done.contains(r))
            .collect()
    }

    /// Whether every row of the shard is done.
    pub fn complete(&self) -> bool {
        self.rows_left().is_empty()
    }

    /// Add a finished row, keeping the order of [`MapFile::cells`].
    pub fn add(&mut self, row: RowResult) {
        self.rows_done.push(row.row);
        self.cells.extend(row.cells);
        self.basins.extend(row.basins);
        self.sort();
    }

    fn sort(&mut self) {
        self.rows_done.sort_unstable();
        self.cells
            .sort_by_key(|c| (c.row, c.column, c.direction == Direction::Down));
        self.basins.sort_by_key(|b| (b.row, b.column));
    }

    /// Write the file atomically (a reader or a crash never sees half of it).
    pub fn save(&self, path: &Path) -> Result<(), MapError> {
        let text = yaml_serde::to_string(self).map_err(|e| file_error(path, e.to_string()))?;
        crate::session::write_atomically(path, text.as_bytes())
            .map_err(|e| file_error(path, format!("cannot be written: {e}")))
    }

    /// The cells of one direction at (row, column), if done.
    pub fn cell(&self, row: usize, column: usize, d: Direction) -> Option<&Cell> {
        self.cells
            .iter()
            .find(|c| c.row == row && c.column == column && c.direction == d)
    }
}

/// The largest map file read [bytes]: a file holds about 0.9 kB a cell (both directions
/// and the basins), so 2 GiB is a map of two million cells, a hundred times the 200 × 100
/// map of issue 15; what bounds the time and memory of a load on any input.
pub const MAX_MAP_BYTES: u64 = 2 << 30;

/// The deepest nesting of a map file: it has four levels; a deeper file is not one.
pub const MAX_MAP_NESTING: usize = 16;

/// Read a map file through the input gate (a regular file, at most [`MAX_MAP_BYTES`],
/// nesting at most [`MAX_MAP_NESTING`]), checking its version and that its hash is its
/// spec's.
pub fn load(path: &Path) -> Result<MapFile, MapError> {
    use crate::session::gate::{Refusal, check_nesting, read_text};
    let refused = |r: Refusal| match r {
        Refusal::Io(e) => file_error(path, format!("cannot be read: {e}")),
        Refusal::Invalid { line, message } => match line {
            Some(l) => file_error(path, format!("line {l}: {message}")),
            None => file_error(path, message),
        },
    };
    let text = read_text(path, MAX_MAP_BYTES).map_err(refused)?;
    check_nesting(&text, MAX_MAP_NESTING).map_err(refused)?;
    let f: MapFile = yaml_serde::from_str(&text)
        .map_err(|e| file_error(path, format!("is not a map file: {e}")))?;
    if f.version != MAP_VERSION {
        return Err(file_error(
            path,
            format!(
                "is a map file of version {}; this program reads version {MAP_VERSION}",
                f.version
            ),
        ));
    }
    if f.map_hash != f.map.hash() {
        return Err(file_error(
            path,
            format!(
                "its map_hash {} is not the hash {} of its map: the file was edited",
                f.map_hash,
                f.map.hash()
            ),
        ));
    }
    Ok(f)
}

/// The shard files of `dir`: every `*.yaml` in it, by name.
fn shard_files(dir: &Path) -> Result<Vec<PathBuf>, MapError> {
    let entries =
        std::fs::read_dir(dir).map_err(|e| file_error(dir, format!("cannot be read: {e}")))?;
    let mut files: Vec<PathBuf> = entries
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_file() && p.extension().is_some_and(|x| x == "yaml"))
        .collect();
    files.sort();
    if files.is_empty() {
        return Err(file_error(dir, "holds no shard file (*.yaml)"));
    }
    Ok(files)
}

/// Merge the shard files of `dir` into the whole map (see the module docs for what is
/// refused).
pub fn merge(dir: &Path) -> Result<MapFile, MapError> {
    let files = shard_files(dir)?;
    let mut shards: Vec<(PathBuf, MapFile)> = Vec::new();
    for path in files {
        let f = load(&path)?;
        if let Some((first, g)) = shards.first() {
            if f.map_hash != g.map_hash || f.shard.count != g.shard.count {
                return Err(file_error(
                    &path,
                    format!(
                        "belongs to another map: hash {} in {} shards, but {} holds hash {} in {} shards",
                        f.map_hash,
                        f.shard.count,
                        first.display(),
                        g.map_hash,
                        g.shard.count
                    ),
                ));
            }
            if let Some((twin, _)) = shards.iter().find(|(_, g)| g.shard == f.shard) {
                return Err(file_error(
                    &path,
                    format!(
                        "is shard {} of {} again: {} holds it already",
                        f.shard.index,
                        f.shard.count,
                        twin.display()
                    ),
                ));
            }
        }
        if !f.complete() {
            return Err(file_error(
                &path,
                format!(
                    "shard {} of {} is not finished: rows {:?} are missing; run it again",
                    f.shard.index,
                    f.shard.count,
                    f.rows_left()
                ),
            ));
        }
        shards.push((path, f));
    }
    let count = shards[0].1.shard.count;
    let missing: Vec<usize> = (0..count)
        .filter(|i| !shards.iter().any(|(_, f)| f.shard.index == *i))
        .collect();
    if !missing.is_empty() {
        let present: Vec<String> = shards
            .iter()
            .map(|(p, _)| p.display().to_string())
            .collect();
        return Err(file_error(
            dir,
            format!(
                "shards {missing:?} of {count} are missing (e.g. {}): the folder holds only {}",
                missing
                    .iter()
                    .map(|i| format!("shard-{i}.yaml"))
                    .collect::<Vec<_>>()
                    .join(", "),
                present.join(", ")
            ),
        ));
    }
    let mut whole = MapFile::new(&shards[0].1.map, ShardId::WHOLE);
    for (_, f) in shards {
        whole.rows_done.extend(f.rows_done);
        whole.cells.extend(f.cells);
        whole.basins.extend(f.basins);
    }
    whole.sort();
    Ok(whole)
}
