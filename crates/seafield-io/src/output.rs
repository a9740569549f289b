//! Safe file output: check early that a path can be written, and replace a file only once
//! its new content is complete.

use std::fs::{self, File, OpenOptions};
use std::io::{self, BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicUsize, Ordering};

use crate::text::one_line;

/// A file that cannot be written. Displays as one line: `out/r.json: cannot write: ...`.
#[derive(Debug, thiserror::Error)]
#[error("{}: cannot write: {problem}", one_line(&path.display().to_string()))]
pub struct OutputError {
    /// The file.
    pub path: PathBuf,
    /// Why, on one line.
    pub problem: String,
}

fn fail(path: &Path, problem: impl Into<String>) -> OutputError {
    OutputError {
        path: path.to_owned(),
        problem: one_line(&problem.into()),
    }
}

/// An I/O error's text without the "(os error N)" tail.
fn io_text(e: &io::Error) -> String {
    let s = e.to_string();
    match s.rfind(" (os error ") {
        Some(i) if s.ends_with(')') => s[..i].to_owned(),
        _ => s,
    }
}

/// The directory `path` is in (`.` for a bare file name).
fn directory_of(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Follows a symbolic link to an existing file, so the file itself is replaced and the
/// link kept.
fn resolve(path: &Path) -> PathBuf {
    match fs::symlink_metadata(path) {
        Ok(m) if m.file_type().is_symlink() => {
            fs::canonicalize(path).unwrap_or_else(|_| path.to_owned())
        }
        _ => path.to_owned(),
    }
}

/// Checks that `path` can be written by [`write_atomic`], without creating or changing it:
/// the directory exists and accepts new files (a probe file is created and removed there),
/// and `path` is not a directory or a read-only file.
///
/// # Errors
/// The first of those that fails.
pub fn check_writable(path: &Path) -> Result<(), OutputError> {
    if path.as_os_str().is_empty() {
        return Err(fail(path, "empty file name"));
    }
    let target = resolve(path);
    if target.is_dir() {
        return Err(fail(path, "is a directory"));
    }
    if target.file_name().is_none() {
        return Err(fail(path, "not a file name"));
    }
    let dir = directory_of(&target);
    match fs::metadata(dir) {
        Ok(m) if m.is_dir() => {}
        Ok(_) => return Err(fail(path, format!("{} is not a directory", dir.display()))),
        Err(e) if e.kind() == io::ErrorKind::NotFound => {
            return Err(fail(
                path,
                format!("directory {} does not exist", dir.display()),
            ));
        }
        Err(e) => return Err(fail(path, format!("{}: {}", dir.display(), io_text(&e)))),
    }
    match fs::metadata(&target) {
        Ok(m) if m.is_dir() => return Err(fail(path, "is a directory")),
        Ok(m) if m.permissions().readonly() => return Err(fail(path, "the file is read-only")),
        Ok(_) => {}
        Err(e) if e.kind() == io::ErrorKind::NotFound => {}
        Err(e) => return Err(fail(path, io_text(&e))),
    }
    let (probe, file) = create_temp(&target, "probe").map_err(|e| {
        fail(
            path,
            format!("cannot create files in {}: {}", dir.display(), io_text(&e)),
        )
    })?;
    drop(file);
    let _ = fs::remove_file(&probe);
    Ok(())
}

/// Creates a new, empty temporary file beside `target`.
fn create_temp(target: &Path, what: &str) -> io::Result<(PathBuf, File)> {
    static COUNTER: AtomicUsize = AtomicUsize::new(0);
    let dir = directory_of(target);
    let name = target
        .file_name()
        .map(|n| n.to_string_lossy().into_owned())
        .unwrap_or_default();
    // Keep the name short enough for file systems that limit a name to 255 bytes.
    let name: String = name.chars().take(100).collect();
    let mut last = None;
    for _ in 0..100 {
        let n = COUNTER.fetch_add(1, Ordering::Relaxed);
        let tmp = dir.join(format!(".{name}.{what}-{}-{n}.tmp", std::process::id()));
        match OpenOptions::new().write(true).create_new(true).open(&tmp) {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.unwrap_or_else(|| io::Error::other("no free temporary name")))
}

/// Removes the temporary file unless it was renamed into place.
struct TempGuard(Option<PathBuf>);

impl Drop for TempGuard {
    fn drop(&mut self) {
        if let Some(p) = self.0.take() {
            let _ = fs::remove_file(p);
        }
    }
}

/// Writes a file safely: `write` fills a temporary file in the same directory, which then
/// replaces `path` by a rename. An existing file is only replaced once the new content is
/// complete and synced, and keeps its permissions; on any error it is left as it was and the
/// temporary file is removed. A symbolic link to a file is followed.
///
/// # Errors
/// The directory or file cannot be written (see [`check_writable`]), or `write` fails.
pub fn write_atomic<F>(path: &Path, write: F) -> Result<(), OutputError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    check_writable(path)?;
    let target = resolve(path);
    let (tmp, file) = create_temp(&target, "new").map_err(|e| fail(path, io_text(&e)))?;
    let mut guard = TempGuard(Some(tmp.clone()));
    let mut w = BufWriter::new(file);
    write(&mut w).map_err(|e| fail(path, io_text(&e)))?;
    let file = w.into_inner().map_err(|e| fail(path, io_text(e.error())))?;
    file.sync_all().map_err(|e| fail(path, io_text(&e)))?;
    drop(file);
    if let Ok(m) = fs::metadata(&target) {
        fs::set_permissions(&tmp, m.permissions()).map_err(|e| fail(path, io_text(&e)))?;
    }
    fs::rename(&tmp, &target).map_err(|e| fail(path, io_text(&e)))?;
    guard.0 = None;
    Ok(())
}

/// [`write_atomic`] with the whole content at hand.
///
/// # Errors
/// As [`write_atomic`].
pub fn write_file_atomic(path: &Path, contents: &[u8]) -> Result<(), OutputError> {
    write_atomic(path, |w| w.write_all(contents))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn entries(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn writes_a_new_file_and_replaces_an_old_one_leaving_no_temporary() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.json");
        write_file_atomic(&p, b"one").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"one");
        write_file_atomic(&p, b"two").unwrap();
        assert_eq!(fs::read(&p).unwrap(), b"two");
        assert_eq!(entries(dir.path()), ["r.json"]);
    }

    #[test]
    fn a_failed_write_leaves_the_old_file_intact() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.json");
        fs::write(&p, "old").unwrap();
        let e = write_atomic(&p, |w| {
            w.write_all(b"half")?;
            Err(io::Error::other("disk on fire"))
        })
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("{}: cannot write: disk on fire", p.display())
        );
        assert_eq!(fs::read(&p).unwrap(), b"old");
        assert_eq!(entries(dir.path()), ["r.json"]);
    }

    #[test]
    fn check_writable_refuses_missing_directories_and_directories_without_touching_anything() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("nope").join("r.json");
        let e = check_writable(&missing).unwrap_err();
        assert!(e.to_string().contains("does not exist"), "{e}");
        let e = check_writable(dir.path()).unwrap_err();
        assert!(
            e.to_string().ends_with("cannot write: is a directory"),
            "{e}"
        );
        let file = dir.path().join("f");
        fs::write(&file, "x").unwrap();
        let e = check_writable(&file.join("r.json")).unwrap_err();
        assert!(e.to_string().contains("is not a directory"), "{e}");
        let fresh = dir.path().join("fresh.json");
        check_writable(&fresh).unwrap();
        assert!(!fresh.exists());
        check_writable(&file).unwrap();
        assert_eq!(fs::read(&file).unwrap(), b"x");
        assert_eq!(entries(dir.path()), ["f"]);
        assert!(check_writable(Path::new("")).is_err());
    }

    #[test]
    fn read_only_files_are_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.json");
        fs::write(&p, "old").unwrap();
        let mut perm = fs::metadata(&p).unwrap().permissions();
        perm.set_readonly(true);
        fs::set_permissions(&p, perm).unwrap();
        assert!(
            check_writable(&p)
                .unwrap_err()
                .to_string()
                .contains("read-only")
        );
        assert!(write_file_atomic(&p, b"new").is_err());
        assert_eq!(fs::read(&p).unwrap(), b"old");
    }

    #[cfg(unix)]
    #[test]
    fn a_symlink_is_followed_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let real = dir.path().join("real.json");
        fs::write(&real, "old").unwrap();
        let link = dir.path().join("link.json");
        std::os::unix::fs::symlink(&real, &link).unwrap();
        write_file_atomic(&link, b"new").unwrap();
        assert!(
            fs::symlink_metadata(&link)
                .unwrap()
                .file_type()
                .is_symlink()
        );
        assert_eq!(fs::read(&real).unwrap(), b"new");
    }
}
