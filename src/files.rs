//! Writing outputs safely: every file is written to a temporary file of its own in the same
//! directory and renamed over the old one, so a reader (or a run killed mid-write) never sees a
//! half-written file. Standard output is written through [`write_stdout`], so a full disk or a
//! closed pipe there is an error, not a panic.

use std::fs::{self, File};
use std::io::Write;
use std::path::Path;

use anyhow::Context;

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
    builder.prefix(".gatebot-").suffix(".tmp");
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
