//! Writing outputs safely: every file is written to a temporary file of its own in the same
//! directory and renamed over the old one, so a reader (or a run killed mid-write) never sees a
//! half-written file. A command claims its output directory first ([`OutDir`]): locked against
//! a second writer, and never replacing a file unasked. Standard output is written through
//! [`write_stdout`], so a full disk or a closed pipe there is an error, not a panic.

use std::fs::{self, File, TryLockError};
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::Context;

use crate::input::bad;

/// How the temporary files of [`write_atomic`] are named: `.gatebot-XXXXXX.tmp`.
const TEMP_PREFIX: &str = ".gatebot-";
const TEMP_SUFFIX: &str = ".tmp";

/// An output directory held by one command for its whole life: created if missing, locked
/// against any other gatebot writing there (an advisory lock on the directory itself, so that
/// nothing is left behind; a `.gatebot.lock` file in it where a directory cannot be opened,
/// on Windows), released when the process ends, killed or not; and checked so that no file
/// is replaced without `--force`.
#[derive(Debug)]
pub struct OutDir {
    path: PathBuf,
    _lock: File,
}

impl OutDir {
    /// Claims `dir` to write `files` (names in it): refused as bad input when another gatebot
    /// holds it, or, unless `force`, when one of `files` is there already.
    pub fn claim(dir: &Path, files: &[&str], force: bool) -> anyhow::Result<Self> {
        let held = Self::lock(dir)?;
        if !force && let Some(taken) = files.iter().find(|f| dir.join(f).exists()) {
            return bad(
                dir.display(),
                format!("holds {taken} already; use --force to replace it, or another --out"),
            );
        }
        Ok(held)
    }

    /// Locks `dir` (created if missing) for a command that goes on with the files there (a
    /// resumed run): refused as bad input when another gatebot holds it. Where the file
    /// system cannot lock, the command goes on with a warning.
    pub fn lock(dir: &Path) -> anyhow::Result<Self> {
        create_dir(dir)?;
        let file = lock_handle(dir).with_context(|| format!("cannot lock {}", dir.display()))?;
        match file.try_lock() {
            Ok(()) => remove_stale_temporaries(dir)?,
            Err(TryLockError::WouldBlock) => {
                return bad(
                    dir.display(),
                    "another gatebot command is writing here; wait for it to end, or use \
                     another --out",
                );
            }
            Err(TryLockError::Error(e)) => eprintln!(
                "gatebot: warning: cannot lock {} ({e}); nothing stops a second writer",
                dir.display()
            ),
        }
        Ok(Self {
            path: dir.to_path_buf(),
            _lock: file,
        })
    }

    /// The directory.
    pub fn path(&self) -> &Path {
        &self.path
    }
}

/// Removes the temporary files that a writer killed mid-write left in `dir` and in its
/// subdirectories (`worlds/`, `jobs/`, `figures/`): while the lock is held, no other gatebot
/// is writing them (where it cannot be taken, they are left).
fn remove_stale_temporaries(dir: &Path) -> anyhow::Result<()> {
    let list = |d: &Path| -> Vec<fs::DirEntry> {
        fs::read_dir(d).map_or_else(|_| Vec::new(), |r| r.filter_map(Result::ok).collect())
    };
    let mut entries = list(dir);
    let subdirs: Vec<PathBuf> = entries
        .iter()
        .filter(|e| e.file_type().is_ok_and(|t| t.is_dir()))
        .map(|e| e.path())
        .collect();
    for sub in subdirs {
        entries.extend(list(&sub));
    }
    for entry in entries {
        let name = entry.file_name().to_string_lossy().into_owned();
        let is_temporary = name.starts_with(TEMP_PREFIX) && name.ends_with(TEMP_SUFFIX);
        if is_temporary && entry.file_type().is_ok_and(|t| t.is_file()) {
            let path = entry.path();
            fs::remove_file(&path).with_context(|| format!("cannot remove {}", path.display()))?;
        }
    }
    Ok(())
}

/// What the lock of `dir` is taken on: the directory itself on Unix.
#[cfg(unix)]
fn lock_handle(dir: &Path) -> std::io::Result<File> {
    File::open(dir)
}

/// What the lock of `dir` is taken on: `.gatebot.lock` in it, where a directory cannot be
/// opened as a file.
#[cfg(not(unix))]
fn lock_handle(dir: &Path) -> std::io::Result<File> {
    File::options()
        .create(true)
        .truncate(false)
        .write(true)
        .open(dir.join(".gatebot.lock"))
}

/// Refuses, unless `force`, to replace the file at `path` (a single-file output such as
/// `export -o`), as bad input naming it.
pub fn refuse_existing(path: &Path, force: bool) -> anyhow::Result<()> {
    if !force && path.exists() {
        return bad(path.display(), "exists already; use --force to replace it");
    }
    Ok(())
}

/// Writes `contents` to `path` atomically: to a new temporary file of its own in the same
/// directory (`tempfile`, so two writers never share one, and a planted link is not followed),
/// then renamed over `path`. With `durable`, the data is synced before the rename and the
/// directory after it, so the file survives a power loss (used for checkpoints and final
/// outputs; syncing every file of every generation would cost milliseconds each).
pub fn write_atomic(path: &Path, contents: &[u8], durable: bool) -> anyhow::Result<()> {
    let dir = path
        .parent()
        .filter(|d| !d.as_os_str().is_empty())
        .unwrap_or(Path::new("."));
    path.file_name().context("output path has no file name")?;
    let result = (|| {
        let mut f = temp_file_in(dir)?;
        f.write_all(contents)?;
        if durable {
            f.as_file().sync_all()?;
        }
        f.persist(path).map_err(|e| e.error)?;
        if durable {
            sync_dir(dir)?;
        }
        Ok::<_, std::io::Error>(())
    })();
    result.with_context(|| format!("cannot write {}", path.display()))
}

/// A new temporary file in `dir`, readable as a file made with `File::create` is (0666 less
/// the umask on Unix; tempfile's own default is 0600).
fn temp_file_in(dir: &Path) -> std::io::Result<tempfile::NamedTempFile> {
    let mut builder = tempfile::Builder::new();
    builder.prefix(TEMP_PREFIX).suffix(TEMP_SUFFIX);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(fs::Permissions::from_mode(0o666));
    }
    builder.tempfile_in(dir)
}

/// Syncs a directory's entries to disk (a rename in it survives a power loss). Windows cannot
/// open a directory as a file, and its renames need no such step.
fn sync_dir(dir: &Path) -> std::io::Result<()> {
    #[cfg(unix)]
    File::open(dir)?.sync_all()?;
    #[cfg(not(unix))]
    let _ = dir;
    Ok(())
}

/// Creates `dir` and its parents.
pub fn create_dir(dir: &Path) -> anyhow::Result<()> {
    fs::create_dir_all(dir).with_context(|| format!("cannot create directory {}", dir.display()))
}

/// Writes one line to standard output (what `outln!` expands to). An error says it was
/// standard output and keeps the I/O error as its source, so that `main` still sees a closed
/// pipe.
pub fn write_stdout(line: std::fmt::Arguments<'_>) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    writeln!(out, "{line}")
        .and_then(|()| out.flush())
        .context("cannot write to standard output")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_held_directory_refuses_a_second_claim_until_released() {
        let dir = tempfile::tempdir().unwrap();
        let first = OutDir::lock(dir.path()).unwrap();
        let second = OutDir::claim(dir.path(), &[], false).unwrap_err();
        assert!(second.to_string().contains("another gatebot"), "{second}");
        drop(first);
        OutDir::claim(dir.path(), &[], false).unwrap();
    }

    #[test]
    fn a_lock_removes_what_a_killed_writer_left_and_nothing_else() {
        let dir = tempfile::tempdir().unwrap();
        fs::create_dir(dir.path().join("jobs")).unwrap();
        let left = ["a.json", ".gatebot-x.json", "jobs/b.json"];
        for name in [&left[..], &[".gatebot-Ab12.tmp", "jobs/.gatebot-Cd34.tmp"]].concat() {
            fs::write(dir.path().join(name), "x").unwrap();
        }
        OutDir::lock(dir.path()).unwrap();
        let mut found: Vec<String> = ["", "jobs/"]
            .iter()
            .flat_map(|sub| {
                fs::read_dir(dir.path().join(sub))
                    .unwrap()
                    .map(|e| e.unwrap())
                    .filter(|e| e.file_type().unwrap().is_file())
                    .map(move |e| format!("{sub}{}", e.file_name().to_string_lossy()))
            })
            .collect();
        found.sort();
        let mut expected = left.map(String::from).to_vec();
        expected.sort();
        assert_eq!(found, expected);
    }

    #[test]
    fn a_claim_refuses_an_existing_file_unless_forced() {
        let dir = tempfile::tempdir().unwrap();
        fs::write(dir.path().join("map.svg"), "<svg/>").unwrap();
        let refused = OutDir::claim(dir.path(), &["map.png", "map.svg"], false).unwrap_err();
        assert!(
            refused.to_string().contains("holds map.svg already"),
            "{refused}"
        );
        OutDir::claim(dir.path(), &["map.png", "map.svg"], true).unwrap();
    }

    #[test]
    fn a_write_replaces_the_file_and_leaves_no_temporary_file() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("run.json");
        write_atomic(&path, b"old", false).unwrap();
        write_atomic(&path, b"new", true).unwrap();
        assert_eq!(fs::read(&path).unwrap(), b"new");
        let names: Vec<_> = fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, ["run.json"]);
    }

    #[cfg(unix)]
    #[test]
    fn a_written_file_is_as_readable_as_a_created_one() {
        use std::os::unix::fs::PermissionsExt;
        let dir = tempfile::tempdir().unwrap();
        let (created, written) = (dir.path().join("a"), dir.path().join("b"));
        File::create(&created).unwrap();
        write_atomic(&written, b"x", false).unwrap();
        let mode = |p: &Path| fs::metadata(p).unwrap().permissions().mode() & 0o777;
        assert_eq!(mode(&written), mode(&created));
    }
}
