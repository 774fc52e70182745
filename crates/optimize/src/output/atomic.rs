//! A file written beside its target and renamed into place when complete,
//! or, for a target that is not a regular file, written to it directly.

use crate::error::RunError;
use std::io::{BufWriter, Write};
use std::os::unix::fs::MetadataExt;
use std::path::{Path, PathBuf};
use std::sync::Mutex;

/// The temporary files being written, which an abort removes
/// ([`remove_temporary_files_and_exit`]). A file is created and
/// registered, and renamed and unregistered, under this lock, so an abort
/// that holds it leaves none behind.
static LIVE: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Inputs of this run (the study, its measured profiles, the shards being
/// merged) as device and inode: no output may be written onto one
/// ([`protect`]).
static INPUTS: Mutex<Vec<(PathBuf, u64, u64)>> = Mutex::new(Vec::new());

fn live() -> std::sync::MutexGuard<'static, Vec<PathBuf>> {
    LIVE.lock().unwrap_or_else(|p| p.into_inner())
}

/// Removes every temporary file still being written and exits with `code`
/// (the abort of a second, late Ctrl-C). Holds the registry's lock until the
/// process ends, so no new temporary file appears meanwhile.
pub fn remove_temporary_files_and_exit(code: i32) -> ! {
    let files = live();
    for f in files.iter() {
        let _ = std::fs::remove_file(f);
    }
    std::process::exit(code)
}

/// Refuses, from now on, every output that is the same file as one of
/// `inputs` (the same device and inode: links and other spellings count).
/// Inputs that cannot be read are skipped (reading them fails elsewhere).
pub fn protect(inputs: &[PathBuf]) {
    let mut held = INPUTS.lock().unwrap_or_else(|p| p.into_inner());
    for p in inputs {
        if let Ok(m) = std::fs::metadata(p) {
            held.push((p.clone(), m.dev(), m.ino()));
        }
    }
}

/// The input `path` is the same file as, if any.
fn protected(path: &Path) -> Option<PathBuf> {
    let m = std::fs::metadata(path).ok()?;
    let held = INPUTS.lock().unwrap_or_else(|p| p.into_inner());
    held.iter()
        .find(|(_, dev, ino)| *dev == m.dev() && *ino == m.ino())
        .map(|(p, _, _)| p.clone())
}

/// True when `a` and `b` name the same file: the same canonical path, or
/// the same device and inode (a hard link). A path that does not exist is
/// the same as no other.
pub fn same_file(a: &Path, b: &Path) -> bool {
    let (Ok(ma), Ok(mb)) = (std::fs::metadata(a), std::fs::metadata(b)) else {
        return false;
    };
    if ma.dev() == mb.dev() && ma.ino() == mb.ino() {
        return true;
    }
    matches!(
        (std::fs::canonicalize(a), std::fs::canonicalize(b)),
        (Ok(x), Ok(y)) if x == y
    )
}

/// The file a path finally names: symbolic links followed (at most 40, as
/// the kernel does), the last one possibly dangling (a new name).
pub fn follow_links(path: &Path) -> std::io::Result<PathBuf> {
    let mut p = path.to_path_buf();
    for _ in 0..40 {
        match std::fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let link = std::fs::read_link(&p)?;
                p = match p.parent() {
                    Some(dir) if link.is_relative() => dir.join(link),
                    _ => link,
                };
            }
            _ => return Ok(p),
        }
    }
    Err(std::io::Error::other("too many levels of symbolic links"))
}

/// What a target path is, for writing.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum TargetKind {
    /// `-`: standard output.
    Stdout,
    /// A regular file or a new name: written beside and renamed.
    File,
    /// A device, FIFO or socket: written directly.
    Stream,
    /// A directory: not a target.
    Directory,
}

/// What `path` is as a target (symbolic links followed).
pub fn target_kind(path: &Path) -> TargetKind {
    if path.as_os_str() == "-" {
        return TargetKind::Stdout;
    }
    match std::fs::metadata(path) {
        Err(_) => TargetKind::File,
        Ok(m) if m.is_dir() => TargetKind::Directory,
        Ok(m) if m.is_file() => TargetKind::File,
        Ok(_) => TargetKind::Stream,
    }
}

enum Out {
    File(std::fs::File),
    Stdout(std::io::Stdout),
}

impl Write for Out {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Out::File(f) => f.write(buf),
            Out::Stdout(s) => s.write(buf),
        }
    }
    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Out::File(f) => f.flush(),
            Out::Stdout(s) => s.flush(),
        }
    }
}

/// A file being written.
///
/// Onto a regular file or a new name, its bytes go to a hidden temporary
/// file beside the target (beside the file a symbolic link finally names,
/// the link kept), renamed over the target by [`AtomicFile::commit`].
/// Dropped without a commit (an error, a panic), the temporary file is
/// removed and the target is untouched: a reader never sees a half-written
/// result. A device, FIFO or socket is written directly (never replaced),
/// and `-` is standard output.
pub struct AtomicFile {
    /// The target as named (for messages).
    path: PathBuf,
    /// Where the temporary file is renamed to, and the temporary file;
    /// `None`: written directly.
    rename: Option<(PathBuf, PathBuf)>,
    file: Option<BufWriter<Out>>,
    committed: bool,
}

impl AtomicFile {
    /// Starts writing `path` (`-`: standard output), creating its directory
    /// as needed.
    pub fn create(path: &Path) -> Result<Self, RunError> {
        let err = |source| RunError::Write {
            path: path.to_path_buf(),
            source,
        };
        let direct = |out| Self {
            path: path.to_path_buf(),
            rename: None,
            file: Some(BufWriter::with_capacity(1 << 20, out)),
            committed: false,
        };
        if path.as_os_str() == "-" {
            return Ok(direct(Out::Stdout(std::io::stdout())));
        }
        if let Some(input) = protected(path) {
            return Err(RunError::Input {
                path: path.to_path_buf(),
                input,
            });
        }
        let target = follow_links(path).map_err(err)?;
        match target_kind(&target) {
            TargetKind::Directory => {
                return Err(err(std::io::Error::new(
                    std::io::ErrorKind::IsADirectory,
                    "is a directory",
                )));
            }
            TargetKind::Stream => {
                let f = std::fs::OpenOptions::new()
                    .write(true)
                    .open(&target)
                    .map_err(err)?;
                return Ok(direct(Out::File(f)));
            }
            TargetKind::File | TargetKind::Stdout => {}
        }
        let dir = match target.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        std::fs::create_dir_all(&dir).map_err(err)?;
        let name = target
            .file_name()
            .map_or_else(|| "result".into(), |n| n.to_string_lossy().into_owned());
        let tmp = dir.join(format!(".{name}.{}.tmp", std::process::id()));
        let file = {
            let mut live = live();
            let f = std::fs::File::create(&tmp).map_err(err)?;
            live.push(tmp.clone());
            f
        };
        Ok(Self {
            path: path.to_path_buf(),
            rename: Some((target, tmp)),
            file: Some(BufWriter::with_capacity(1 << 20, Out::File(file))),
            committed: false,
        })
    }

    /// The target's path.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Flushes, syncs and renames the file into place (a direct target:
    /// flushes it; a failed write, such as a full device, is an error).
    pub fn commit(mut self) -> Result<(), RunError> {
        let result = (|| {
            let out = match self.file.take() {
                Some(f) => Some(f.into_inner().map_err(|e| e.into_error())?),
                None => None,
            };
            match (&self.rename, out) {
                (Some((target, tmp)), out) => {
                    if let Some(Out::File(f)) = &out {
                        f.sync_all()?;
                    }
                    let mut live = live();
                    std::fs::rename(tmp, target)?;
                    live.retain(|t| t != tmp);
                    Ok(())
                }
                (None, Some(mut out)) => out.flush(),
                (None, None) => Ok(()),
            }
        })();
        self.committed = result.is_ok();
        result.map_err(|source| RunError::Write {
            path: self.path.clone(),
            source,
        })
    }
}

impl Write for AtomicFile {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.file {
            Some(f) => f.write(buf),
            None => Err(std::io::Error::other("already committed")),
        }
    }
    fn write_all(&mut self, buf: &[u8]) -> std::io::Result<()> {
        match &mut self.file {
            Some(f) => f.write_all(buf),
            None => Err(std::io::Error::other("already committed")),
        }
    }
    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.file {
            Some(f) => f.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        if !self.committed {
            // A direct target's buffered bytes are not flushed: drop them.
            if let Some(f) = self.file.take() {
                let _ = f.into_parts();
            }
            if let Some((_, tmp)) = &self.rename {
                let mut live = live();
                let _ = std::fs::remove_file(tmp);
                live.retain(|t| t != tmp);
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_symlink_is_written_through_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.json");
        std::fs::write(&real, "old").unwrap();
        let link = dir.path().join("link.json");
        std::os::unix::fs::symlink("real.json", &link).unwrap();
        let mut f = AtomicFile::create(&link).unwrap();
        f.write_all(b"new").unwrap();
        f.commit().unwrap();
        assert!(
            std::fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(std::fs::read_to_string(&real).unwrap(), "new");
        let left: Vec<_> = std::fs::read_dir(dir.path()).unwrap().collect();
        assert_eq!(left.len(), 2, "no temporary file left");
    }

    #[test]
    fn a_dropped_file_leaves_nothing_and_is_unregistered() {
        let dir = tempfile::tempdir().unwrap();
        let target = dir.path().join("r.json");
        let mut f = AtomicFile::create(&target).unwrap();
        f.write_all(b"half").unwrap();
        let tmp = f.rename.as_ref().unwrap().1.clone();
        assert!(live().contains(&tmp));
        drop(f);
        assert!(!live().contains(&tmp));
        assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0);
    }

    #[test]
    fn same_file_sees_links_and_spellings() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.json");
        std::fs::write(&a, "x").unwrap();
        let hard = dir.path().join("hard.json");
        std::fs::hard_link(&a, &hard).unwrap();
        let soft = dir.path().join("soft.json");
        std::os::unix::fs::symlink(&a, &soft).unwrap();
        let dotted = dir.path().join(".").join("a.json");
        for b in [&hard, &soft, &dotted] {
            assert!(same_file(&a, b), "{}", b.display());
        }
        assert!(!same_file(&a, &dir.path().join("new.json")));
    }
}
