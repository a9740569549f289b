//! Safe file output: check early that a path can be written, and replace a file only once
//! its new content is complete.
//!
//! What a path names decides how it is written:
//! - a regular file (or a new one) is replaced by a rename of a complete temporary file,
//!   keeping the old file's permissions (and, where allowed, its owner);
//! - a regular file with several hard links is rewritten in place, so that every name sees
//!   the new content (a rename would give only this name a new file); the old content is
//!   copied aside first and put back if the rewrite fails;
//! - a symbolic link is followed: its target is written as above and the link kept; a
//!   dangling link creates the file it points to (a relative link is resolved from the
//!   link's directory); a loop of links is an error;
//! - a character device (such as `/dev/null`) or a FIFO is opened and written directly, with
//!   no temporary file; opening a FIFO waits for a reader;
//! - a directory, a block device or a socket is refused.

use std::fs::{self, File, Metadata, OpenOptions};
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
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

/// How many hard links the file has (1 where that is not known).
#[cfg(unix)]
fn links(m: &Metadata) -> u64 {
    std::os::unix::fs::MetadataExt::nlink(m)
}

#[cfg(not(unix))]
fn links(_: &Metadata) -> u64 {
    1
}

/// For what is neither a regular file nor a directory: `Ok` for a character device or a
/// FIFO, which are written directly, else why it is refused.
#[cfg(unix)]
fn special(ft: fs::FileType) -> Result<(), &'static str> {
    use std::os::unix::fs::FileTypeExt;
    if ft.is_char_device() || ft.is_fifo() {
        Ok(())
    } else if ft.is_block_device() {
        Err("is a block device")
    } else if ft.is_socket() {
        Err("is a socket")
    } else {
        Err("is not a regular file")
    }
}

#[cfg(not(unix))]
fn special(_: fs::FileType) -> Result<(), &'static str> {
    Err("is not a regular file")
}

/// Gives `new` the owner and group of `old` where allowed (as root, or a group of the
/// user's own); nothing is lost when it is not.
#[cfg(unix)]
fn keep_owner(new: &File, old: &Metadata) {
    use std::os::unix::fs::MetadataExt;
    let _ = std::os::unix::fs::fchown(new, Some(old.uid()), Some(old.gid()));
}

#[cfg(not(unix))]
fn keep_owner(_: &File, _: &Metadata) {}

/// How many symbolic links are followed before giving up (Linux's own limit).
const MAX_LINKS: usize = 40;

/// How an output path is written.
#[derive(Debug, PartialEq, Eq)]
enum Target {
    /// A regular file, or none yet: a temporary file is renamed to this path.
    Replace(PathBuf),
    /// A regular file with other hard links: this path is rewritten in place.
    InPlace(PathBuf),
    /// A character device or a FIFO: this path is opened and written directly.
    Through(PathBuf),
}

/// Follows a symbolic link that leads to nothing (the `stat` of `path` failed) to the path
/// it finally names, each relative link resolved from its own directory.
fn follow_dangling(path: &Path) -> Result<PathBuf, OutputError> {
    let mut p = path.to_owned();
    for _ in 0..MAX_LINKS {
        match fs::symlink_metadata(&p) {
            Ok(m) if m.file_type().is_symlink() => {
                let to = fs::read_link(&p).map_err(|e| fail(path, io_text(&e)))?;
                p = if to.is_absolute() {
                    to
                } else {
                    directory_of(&p).join(to)
                };
            }
            _ => return Ok(p),
        }
    }
    Err(fail(
        path,
        "a loop of symbolic links (or more than 40 in a row)",
    ))
}

/// What `path` names, following symbolic links; refuses what cannot be written.
fn classify(path: &Path) -> Result<Target, OutputError> {
    if path.as_os_str().is_empty() {
        return Err(fail(path, "empty file name"));
    }
    let is_link = fs::symlink_metadata(path).is_ok_and(|m| m.file_type().is_symlink());
    match fs::metadata(path) {
        Ok(m) => existing(path, is_link, &m),
        // A dangling link (or a loop): the file it leads to is created.
        Err(_) if is_link => Ok(Target::Replace(follow_dangling(path)?)),
        // Missing, or an error that `check` reports after looking at the directory.
        Err(_) => Ok(Target::Replace(path.to_owned())),
    }
}

/// How an existing `path` (`m`: its metadata, links followed) is written.
fn existing(path: &Path, is_link: bool, m: &Metadata) -> Result<Target, OutputError> {
    let ft = m.file_type();
    if ft.is_dir() {
        return Err(fail(path, "is a directory"));
    }
    if ft.is_file() {
        // Rename over the file itself, so that the link stays a link.
        let file = if is_link {
            fs::canonicalize(path).map_err(|e| fail(path, io_text(&e)))?
        } else {
            path.to_owned()
        };
        return Ok(if links(m) > 1 {
            Target::InPlace(file)
        } else {
            Target::Replace(file)
        });
    }
    match special(ft) {
        Ok(()) => Ok(Target::Through(path.to_owned())),
        Err(what) => Err(fail(
            path,
            format!("{what} (only regular files, character devices and FIFOs are written)"),
        )),
    }
}

/// [`check_writable`], saying how the path is then written.
fn check(path: &Path) -> Result<Target, OutputError> {
    let target = classify(path)?;
    let file = match &target {
        Target::Through(p) => {
            // Not opened here: opening a FIFO waits for a reader, and opening some devices
            // (tapes, watchdogs) does something by itself.
            if fs::metadata(p).is_ok_and(|m| m.permissions().readonly()) {
                return Err(fail(path, "the file is read-only"));
            }
            return Ok(target);
        }
        Target::Replace(p) | Target::InPlace(p) => p,
    };
    if file.file_name().is_none() {
        return Err(fail(path, "not a file name"));
    }
    let dir = directory_of(file);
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
    match fs::metadata(file) {
        Ok(m) if m.is_dir() => return Err(fail(path, "is a directory")),
        Ok(m) if m.permissions().readonly() => return Err(fail(path, "the file is read-only")),
        Ok(_) => {}
        Err(e) if e.kind() == io::ErrorKind::NotFound => {}
        Err(e) => return Err(fail(path, io_text(&e))),
    }
    let (probe, probe_file) = create_temp(file, "probe").map_err(|e| {
        fail(
            path,
            format!("cannot create files in {}: {}", dir.display(), io_text(&e)),
        )
    })?;
    drop(probe_file);
    let _ = fs::remove_file(&probe);
    Ok(target)
}

/// Checks that `path` can be written by [`write_atomic`], without creating or changing it.
///
/// For a regular file, a new one, or a dangling symbolic link: the directory exists and
/// accepts new files (a probe file is created and removed there), and the file is not
/// read-only. For a character device or a FIFO: only that it is not read-only; it is not
/// opened (that would wait for a FIFO's reader), so a device that refuses writing is only
/// found out by [`write_atomic`]. A directory, a block device, a socket and a loop of
/// symbolic links are refused.
///
/// # Errors
/// The first of those that fails.
pub fn check_writable(path: &Path) -> Result<(), OutputError> {
    check(path).map(drop)
}

/// Creates a new, empty temporary file beside `target`, open for reading and writing.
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
        match OpenOptions::new()
            .read(true)
            .write(true)
            .create_new(true)
            .open(&tmp)
        {
            Ok(f) => return Ok((tmp, f)),
            Err(e) if e.kind() == io::ErrorKind::AlreadyExists => last = Some(e),
            Err(e) => return Err(e),
        }
    }
    Err(last.unwrap_or_else(|| io::Error::other("no free temporary name")))
}

/// Removes the temporary file unless it was renamed into place (or must be kept).
struct TempGuard(Option<PathBuf>);

impl Drop for TempGuard {
    fn drop(&mut self) {
        if let Some(p) = self.0.take() {
            let _ = fs::remove_file(p);
        }
    }
}

/// Writes a file safely, without ever leaving it half-written.
///
/// A regular file (or a new one) is replaced by a rename: `write` fills a temporary file in
/// the same directory, which replaces `path` only once the new content is complete and
/// synced; it keeps the old file's permissions, and its owner and group where allowed. A
/// regular file with several hard links is rewritten in place instead, so that all its
/// names see the new content: the content is made in memory, the old one copied to a
/// temporary file beside it, and put back if the rewrite fails. A symbolic link is
/// followed and kept: its target is replaced, or created for a dangling link. A character
/// device or a FIFO is opened and written directly once `write` has made the whole content
/// in memory; opening a FIFO waits until a reader opens it. On any error an existing
/// regular file is left as it was and the temporary files are removed.
///
/// Several outputs of one command: [`Staged`].
///
/// # Errors
/// The path cannot be written (see [`check_writable`]), `write` fails, or writing fails
/// (for example `/dev/full`: no space left on device).
pub fn write_atomic<F>(path: &Path, write: F) -> Result<(), OutputError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let mut staged = Staged::new();
    staged.stage(path, write)?;
    staged.commit()
}

/// The outputs of one command, each made complete before any is put in place: a command
/// that writes a report, a CSV and a plot either replaces all three or, when one of them
/// cannot be made (a full disk, a device that refuses writing), none of the files.
///
/// [`Staged::stage`] makes an output's content (in a temporary file beside a regular file,
/// in memory for the rest); [`Staged::commit`] puts them in place: first the character
/// devices and FIFOs (which may still refuse: `/dev/full`), then the files rewritten in
/// place (each put back if its rewrite fails), last the renames of the temporary files
/// over the regular files, which do not fail once the temporary file exists beside its
/// target. Dropped without a commit, it removes its temporary files and changes nothing.
#[derive(Default)]
pub struct Staged {
    pending: Vec<Pending>,
}

/// One staged output: the path as the user gave it, the file it names, and how it is put
/// in place.
struct Pending {
    path: PathBuf,
    file: PathBuf,
    put: Put,
}

/// How a staged output is put in place.
enum Put {
    /// Content for a character device or a FIFO.
    Through(Vec<u8>),
    /// Content for a regular file with several hard links.
    InPlace(Vec<u8>),
    /// A complete temporary file to rename over the file.
    Rename(TempGuard),
}

impl Put {
    /// Where it comes in [`Staged::commit`]: the writes that may still fail first, the
    /// renames (which do not, once their temporary file exists) last.
    fn rank(&self) -> u8 {
        match self {
            Put::Through(_) => 0,
            Put::InPlace(_) => 1,
            Put::Rename(_) => 2,
        }
    }
}

impl Staged {
    /// Nothing staged yet.
    pub fn new() -> Self {
        Staged::default()
    }

    /// Makes the content of the output `path` with `write`, to be put in place by
    /// [`Staged::commit`] (see [`write_atomic`] for how each kind of path is written).
    ///
    /// # Errors
    /// The path cannot be written ([`check_writable`]), or `write` or the temporary file
    /// fails; nothing is changed then.
    pub fn stage<F>(&mut self, path: &Path, write: F) -> Result<(), OutputError>
    where
        F: FnOnce(&mut dyn Write) -> io::Result<()>,
    {
        let (file, put) = match check(path)? {
            Target::Replace(file) => {
                let tmp = fill_temp(path, &file, write)?;
                (file, Put::Rename(tmp))
            }
            Target::InPlace(file) => (file, Put::InPlace(in_memory(path, write)?)),
            Target::Through(file) => (file, Put::Through(in_memory(path, write)?)),
        };
        self.pending.push(Pending {
            path: path.to_owned(),
            file,
            put,
        });
        Ok(())
    }

    /// [`Staged::stage`] with the whole content at hand.
    ///
    /// # Errors
    /// As [`Staged::stage`].
    pub fn stage_bytes(&mut self, path: &Path, contents: &[u8]) -> Result<(), OutputError> {
        self.stage(path, |w| w.write_all(contents))
    }

    /// Puts every staged output in place, in the order the type's documentation gives.
    ///
    /// # Errors
    /// The first output that fails; those after it in that order are left as they were
    /// (and their temporary files removed).
    pub fn commit(self) -> Result<(), OutputError> {
        let mut pending = self.pending;
        pending.sort_by_key(|p| p.put.rank());
        for Pending { path, file, put } in pending {
            match put {
                Put::Through(content) => write_through(&path, &file, &content)?,
                Put::InPlace(content) => rewrite_in_place(&path, &file, &content)?,
                Put::Rename(tmp) => rename_into(&path, &file, tmp)?,
            }
        }
        Ok(())
    }
}

/// The content of `write` as a complete, synced temporary file beside `file`, with the old
/// file's permissions and owner (removed when the guard is dropped).
fn fill_temp<F>(path: &Path, file: &Path, write: F) -> Result<TempGuard, OutputError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let err = |e: &io::Error| fail(path, io_text(e));
    let (tmp, tmp_file) = create_temp(file, "new").map_err(|e| err(&e))?;
    let guard = TempGuard(Some(tmp));
    // The old file's owner and permissions before any content, so that the content of a
    // private file is never readable by others.
    if let Ok(m) = fs::symlink_metadata(file) {
        if m.is_file() {
            // The owner first: changing it may clear the set-user-ID bits.
            keep_owner(&tmp_file, &m);
            tmp_file
                .set_permissions(m.permissions())
                .map_err(|e| err(&e))?;
        }
    }
    let mut w = BufWriter::new(tmp_file);
    write(&mut w).map_err(|e| err(&e))?;
    let tmp_file = w.into_inner().map_err(|e| err(e.error()))?;
    tmp_file.sync_all().map_err(|e| err(&e))?;
    Ok(guard)
}

/// Renames the complete temporary file of `tmp` to `file`.
fn rename_into(path: &Path, file: &Path, mut tmp: TempGuard) -> Result<(), OutputError> {
    let err = |e: &io::Error| fail(path, io_text(e));
    // Only a regular file with no other link, or nothing, may be renamed over: checked
    // again in case the path was changed while the content was made.
    match fs::symlink_metadata(file) {
        Ok(m) if m.is_file() && links(&m) == 1 => {}
        Err(e) if e.kind() == io::ErrorKind::NotFound => {}
        Ok(_) => return Err(fail(path, "changed while the new content was made")),
        Err(e) => return Err(err(&e)),
    }
    let Some(from) = tmp.0.as_deref() else {
        return Err(fail(path, "no temporary file"));
    };
    fs::rename(from, file).map_err(|e| err(&e))?;
    tmp.0 = None;
    Ok(())
}

/// The content `write` makes.
fn in_memory<F>(path: &Path, write: F) -> Result<Vec<u8>, OutputError>
where
    F: FnOnce(&mut dyn Write) -> io::Result<()>,
{
    let mut buf = Vec::new();
    write(&mut buf).map_err(|e| fail(path, io_text(&e)))?;
    Ok(buf)
}

/// Rewrites the regular file `file` in place with `content`, putting the old content back
/// if that fails.
fn rewrite_in_place(path: &Path, file: &Path, content: &[u8]) -> Result<(), OutputError> {
    rewrite_in_place_with(path, file, |f| {
        f.set_len(0)?;
        f.write_all(content)?;
        f.sync_all()
    })
}

/// [`rewrite_in_place`], with `rewrite` writing the new content to the open file.
fn rewrite_in_place_with(
    path: &Path,
    file: &Path,
    rewrite: impl FnOnce(&mut File) -> io::Result<()>,
) -> Result<(), OutputError> {
    let err = |e: &io::Error| fail(path, io_text(e));
    let (backup, mut backup_file) = create_temp(file, "old").map_err(|e| err(&e))?;
    let mut guard = TempGuard(Some(backup.clone()));
    let mut old = File::open(file).map_err(|e| err(&e))?;
    // Only those who may read the file may read its copy.
    if let Ok(m) = old.metadata() {
        backup_file
            .set_permissions(m.permissions())
            .map_err(|e| err(&e))?;
    }
    io::copy(&mut old, &mut backup_file).map_err(|e| err(&e))?;
    backup_file.sync_all().map_err(|e| err(&e))?;
    drop(old);
    let mut f = OpenOptions::new()
        .write(true)
        .open(file)
        .map_err(|e| err(&e))?;
    let Err(e) = rewrite(&mut f) else {
        return Ok(());
    };
    let restored = f
        .set_len(0)
        .and_then(|()| f.seek(SeekFrom::Start(0)))
        .and_then(|_| backup_file.seek(SeekFrom::Start(0)))
        .and_then(|_| io::copy(&mut backup_file, &mut f))
        .and_then(|_| f.sync_all());
    match restored {
        Ok(()) => Err(fail(
            path,
            format!("{} (the old content was put back)", io_text(&e)),
        )),
        Err(_) => {
            guard.0 = None;
            Err(fail(
                path,
                format!(
                    "{}; the old content is kept in {}",
                    io_text(&e),
                    backup.display()
                ),
            ))
        }
    }
}

/// Opens the character device or FIFO `file` and writes `content` to it.
fn write_through(path: &Path, file: &Path, content: &[u8]) -> Result<(), OutputError> {
    let err = |e: &io::Error| fail(path, io_text(e));
    // Blocks until a FIFO has a reader, as a shell's `>` does.
    let mut f = OpenOptions::new()
        .write(true)
        .open(file)
        .map_err(|e| err(&e))?;
    f.write_all(content).map_err(|e| err(&e))?;
    f.flush().map_err(|e| err(&e))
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

    /// The names in `dir`, sorted (temporary files left behind would show here).
    pub(super) fn entries(dir: &Path) -> Vec<String> {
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
        assert!(fs::symlink_metadata(&real).unwrap().is_file());
        assert_eq!(entries(dir.path()), ["link.json", "real.json"]);
    }
}

/// Links, hard links, devices, FIFOs and sockets.
#[cfg(all(test, unix))]
mod unix_tests {
    use std::os::unix::fs::{FileTypeExt, MetadataExt, PermissionsExt, symlink};
    use std::process::Command;
    use std::sync::mpsc;
    use std::time::Duration;

    use super::tests::entries;
    use super::*;

    fn is_link(p: &Path) -> bool {
        fs::symlink_metadata(p).unwrap().file_type().is_symlink()
    }

    fn mkfifo(p: &Path) {
        let ok = Command::new("mkfifo").arg(p).status().unwrap().success();
        assert!(ok, "mkfifo {}", p.display());
        assert!(fs::symlink_metadata(p).unwrap().file_type().is_fifo());
    }

    /// A device node made in a test's own directory (needs root), so that a mistake can
    /// never replace the machine's own `/dev` entries.
    fn mknod(p: &Path, kind: &str, major: u32, minor: u32) -> Option<PathBuf> {
        let ok = Command::new("mknod")
            .arg(p)
            .arg(kind)
            .arg(major.to_string())
            .arg(minor.to_string())
            .stderr(std::process::Stdio::null())
            .status()
            .is_ok_and(|s| s.success());
        ok.then(|| p.to_owned())
    }

    /// A character device like `/dev/null` (minor 3) or `/dev/full` (minor 7): a node in
    /// `dir` where one can be made, else the machine's own (which only root could replace,
    /// and root can make the node).
    fn char_device(dir: &Path, name: &str, minor: u32) -> PathBuf {
        let p = mknod(&dir.join(name), "c", 1, minor)
            .unwrap_or_else(|| PathBuf::from(format!("/dev/{name}")));
        assert!(
            fs::symlink_metadata(&p)
                .unwrap()
                .file_type()
                .is_char_device()
        );
        p
    }

    /// Runs `f` in a thread and fails if it takes more than 10 s (it would block).
    fn within_10_s<T: Send + 'static>(f: impl FnOnce() -> T + Send + 'static) -> T {
        let (tx, rx) = mpsc::channel();
        std::thread::spawn(move || {
            let _ = tx.send(f());
        });
        rx.recv_timeout(Duration::from_secs(10))
            .expect("blocked for 10 s")
    }

    #[test]
    fn a_dangling_relative_link_creates_its_target_beside_the_link() {
        let dir = tempfile::tempdir().unwrap();
        fs::create_dir(dir.path().join("links")).unwrap();
        fs::create_dir(dir.path().join("out")).unwrap();
        let link = dir.path().join("links").join("r.json");
        // Relative to the link's directory, not to the current one.
        symlink("../out/real.json", &link).unwrap();
        check_writable(&link).unwrap();
        assert_eq!(entries(&dir.path().join("out")), Vec::<String>::new());
        write_file_atomic(&link, b"new").unwrap();
        assert!(is_link(&link));
        assert_eq!(fs::read_link(&link).unwrap(), Path::new("../out/real.json"));
        let real = dir.path().join("out").join("real.json");
        assert!(fs::symlink_metadata(&real).unwrap().is_file());
        assert_eq!(fs::read(&real).unwrap(), b"new");
        assert_eq!(entries(&dir.path().join("out")), ["real.json"]);
        assert_eq!(entries(&dir.path().join("links")), ["r.json"]);
    }

    #[test]
    fn a_chain_of_links_ending_nowhere_creates_the_last_target() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a");
        symlink("b", &a).unwrap();
        symlink(dir.path().join("c"), dir.path().join("b")).unwrap();
        write_file_atomic(&a, b"x").unwrap();
        assert!(is_link(&a) && is_link(&dir.path().join("b")));
        assert_eq!(fs::read(dir.path().join("c")).unwrap(), b"x");
        assert_eq!(entries(dir.path()), ["a", "b", "c"]);
    }

    #[test]
    fn a_dangling_link_into_a_missing_directory_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let link = dir.path().join("r.json");
        symlink("nope/real.json", &link).unwrap();
        let e = check_writable(&link).unwrap_err().to_string();
        assert!(e.contains("does not exist"), "{e}");
        assert!(write_file_atomic(&link, b"x").is_err());
        assert_eq!(entries(dir.path()), ["r.json"]);
    }

    #[test]
    fn a_loop_of_links_is_refused_and_left_alone() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.json");
        let b = dir.path().join("b.json");
        symlink("b.json", &a).unwrap();
        symlink("a.json", &b).unwrap();
        let me = dir.path().join("me.json");
        symlink("me.json", &me).unwrap();
        for p in [&a, &me] {
            let e = check_writable(p).unwrap_err().to_string();
            assert_eq!(
                e,
                format!(
                    "{}: cannot write: a loop of symbolic links (or more than 40 in a row)",
                    p.display()
                )
            );
            assert!(write_file_atomic(p, b"x").is_err());
        }
        assert!(is_link(&a) && is_link(&b) && is_link(&me));
        assert_eq!(entries(dir.path()), ["a.json", "b.json", "me.json"]);
    }

    #[test]
    fn a_link_to_a_directory_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let link = dir.path().join("d");
        symlink(".", &link).unwrap();
        let e = check_writable(&link).unwrap_err().to_string();
        assert!(e.ends_with("cannot write: is a directory"), "{e}");
    }

    #[test]
    fn a_link_into_another_directory_replaces_the_file_there() {
        let dir = tempfile::tempdir().unwrap();
        fs::create_dir(dir.path().join("out")).unwrap();
        let real = dir.path().join("out").join("real.json");
        fs::write(&real, "old").unwrap();
        fs::set_permissions(&real, fs::Permissions::from_mode(0o640)).unwrap();
        let link = dir.path().join("r.json");
        symlink("out/real.json", &link).unwrap();
        write_file_atomic(&link, b"new").unwrap();
        assert!(is_link(&link));
        assert_eq!(fs::read(&real).unwrap(), b"new");
        let m = fs::symlink_metadata(&real).unwrap();
        assert!(m.is_file());
        assert_eq!(m.mode() & 0o7777, 0o640);
        assert_eq!(entries(&dir.path().join("out")), ["real.json"]);
        assert_eq!(entries(dir.path()), ["out", "r.json"]);
    }

    #[test]
    fn a_replaced_file_keeps_its_permissions_and_owner() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("r.json");
        fs::write(&p, "old").unwrap();
        fs::set_permissions(&p, fs::Permissions::from_mode(0o600)).unwrap();
        let root = fs::metadata(&p).unwrap().uid() == 0;
        if root {
            std::os::unix::fs::chown(&p, Some(4321), Some(4321)).unwrap();
        }
        let ino = fs::metadata(&p).unwrap().ino();
        write_file_atomic(&p, b"new").unwrap();
        let m = fs::metadata(&p).unwrap();
        assert_ne!(m.ino(), ino, "not replaced by a rename");
        assert_eq!(m.mode() & 0o7777, 0o600);
        if root {
            assert_eq!((m.uid(), m.gid()), (4321, 4321));
        }
        assert_eq!(fs::read(&p).unwrap(), b"new");
    }

    #[test]
    fn a_hard_linked_file_is_rewritten_in_place_for_both_names() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.json");
        let b = dir.path().join("b.json");
        fs::write(&a, "old content, longer than the new").unwrap();
        fs::set_permissions(&a, fs::Permissions::from_mode(0o604)).unwrap();
        fs::hard_link(&a, &b).unwrap();
        let ino = fs::metadata(&a).unwrap().ino();
        write_file_atomic(&a, b"new").unwrap();
        for p in [&a, &b] {
            let m = fs::symlink_metadata(p).unwrap();
            assert!(m.is_file());
            assert_eq!((m.ino(), m.nlink()), (ino, 2), "{}", p.display());
            assert_eq!(m.mode() & 0o7777, 0o604);
            assert_eq!(fs::read(p).unwrap(), b"new");
        }
        assert_eq!(entries(dir.path()), ["a.json", "b.json"]);
    }

    #[test]
    fn a_failed_write_leaves_a_hard_linked_file_intact() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.json");
        let b = dir.path().join("b.json");
        fs::write(&a, "old").unwrap();
        fs::hard_link(&a, &b).unwrap();
        let e = write_atomic(&b, |w| {
            w.write_all(b"half")?;
            Err(io::Error::other("disk on fire"))
        })
        .unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("{}: cannot write: disk on fire", b.display())
        );
        for p in [&a, &b] {
            assert_eq!(fs::read(p).unwrap(), b"old");
            assert_eq!(fs::metadata(p).unwrap().nlink(), 2);
        }
        assert_eq!(entries(dir.path()), ["a.json", "b.json"]);
    }

    #[test]
    fn rewriting_in_place_puts_the_old_content_back_when_it_fails() {
        let dir = tempfile::tempdir().unwrap();
        let a = dir.path().join("a.json");
        fs::write(&a, "old").unwrap();
        fs::hard_link(&a, dir.path().join("b.json")).unwrap();
        // A rewrite that fails half-way, after truncating the file.
        let e = rewrite_in_place_with(&a, &a, |f| {
            f.set_len(0)?;
            f.write_all(b"ha")?;
            Err(io::Error::other("write failed"))
        })
        .unwrap_err()
        .to_string();
        assert!(
            e.ends_with("write failed (the old content was put back)"),
            "{e}"
        );
        assert_eq!(fs::read(&a).unwrap(), b"old");
        assert_eq!(entries(dir.path()), ["a.json", "b.json"]);
    }

    #[test]
    fn a_fifo_is_written_through_and_not_opened_by_the_check() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("r.fifo");
        mkfifo(&fifo);
        // No reader: the check must neither block nor leave anything behind.
        let f = fifo.clone();
        within_10_s(move || check_writable(&f)).unwrap();
        assert_eq!(entries(dir.path()), ["r.fifo"]);
        let f = fifo.clone();
        let reader = std::thread::spawn(move || fs::read(f).unwrap());
        let f = fifo.clone();
        within_10_s(move || write_file_atomic(&f, b"through the pipe")).unwrap();
        // Bounded: were the FIFO replaced by a file, the reader would wait for ever.
        assert_eq!(
            within_10_s(move || reader.join().unwrap()),
            b"through the pipe"
        );
        assert!(fs::symlink_metadata(&fifo).unwrap().file_type().is_fifo());
        assert_eq!(entries(dir.path()), ["r.fifo"]);
    }

    #[test]
    fn a_link_to_a_fifo_is_written_through() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("r.fifo");
        mkfifo(&fifo);
        let link = dir.path().join("r.json");
        symlink("r.fifo", &link).unwrap();
        let f = fifo.clone();
        let reader = std::thread::spawn(move || fs::read(f).unwrap());
        within_10_s(move || write_file_atomic(&link, b"x")).unwrap();
        assert_eq!(within_10_s(move || reader.join().unwrap()), b"x");
        assert!(is_link(&dir.path().join("r.json")));
        assert_eq!(entries(dir.path()), ["r.fifo", "r.json"]);
    }

    #[test]
    fn a_failed_content_is_not_sent_to_a_fifo() {
        let dir = tempfile::tempdir().unwrap();
        let fifo = dir.path().join("r.fifo");
        mkfifo(&fifo);
        // Nothing reads: were the FIFO opened, this would block.
        let f = fifo.clone();
        let e = within_10_s(move || {
            write_atomic(&f, |w| {
                w.write_all(b"half")?;
                Err(io::Error::other("disk on fire"))
            })
        })
        .unwrap_err();
        assert!(e.to_string().ends_with("cannot write: disk on fire"), "{e}");
        assert_eq!(entries(dir.path()), ["r.fifo"]);
    }

    #[test]
    fn a_null_device_is_written_through_and_kept() {
        let dir = tempfile::tempdir().unwrap();
        let null = char_device(dir.path(), "null", 3);
        let rdev = fs::symlink_metadata(&null).unwrap().rdev();
        check_writable(&null).unwrap();
        write_file_atomic(&null, b"gone").unwrap();
        let m = fs::symlink_metadata(&null).unwrap();
        assert!(m.file_type().is_char_device());
        assert_eq!(m.rdev(), rdev);
        let left = entries(dir.path());
        assert!(left.is_empty() || left == ["null"], "{left:?}");
    }

    #[test]
    fn a_full_device_gives_a_clean_error_and_is_kept() {
        let dir = tempfile::tempdir().unwrap();
        let full = char_device(dir.path(), "full", 7);
        check_writable(&full).unwrap();
        let e = write_file_atomic(&full, b"no room").unwrap_err();
        assert_eq!(
            e.to_string(),
            format!("{}: cannot write: No space left on device", full.display())
        );
        assert!(
            fs::symlink_metadata(&full)
                .unwrap()
                .file_type()
                .is_char_device()
        );
        let left = entries(dir.path());
        assert!(left.is_empty() || left == ["full"], "{left:?}");
    }

    #[test]
    fn staged_outputs_are_all_put_in_place_or_none_of_the_files() {
        let dir = tempfile::tempdir().unwrap();
        let (report, csv) = (dir.path().join("r.json"), dir.path().join("r.csv"));
        fs::write(&report, "old report").unwrap();
        fs::write(&csv, "old csv").unwrap();
        // A device that refuses the content, committed after the files were made: the
        // files are left as they were, and no temporary file is left behind.
        let full = char_device(dir.path(), "full", 7);
        // The directory's entries but the device.
        let files_left = || {
            let mut left = entries(dir.path());
            left.retain(|n| n != "full");
            left
        };
        let mut staged = Staged::new();
        staged.stage_bytes(&report, b"new report").unwrap();
        staged.stage_bytes(&csv, b"new csv").unwrap();
        staged.stage_bytes(&full, b"no room").unwrap();
        let e = staged.commit().unwrap_err();
        assert!(e.to_string().ends_with("No space left on device"), "{e}");
        assert_eq!(fs::read(&report).unwrap(), b"old report");
        assert_eq!(fs::read(&csv).unwrap(), b"old csv");
        assert_eq!(files_left(), ["r.csv", "r.json"]);
        // A content that fails to be made: nothing is changed either.
        let mut staged = Staged::new();
        staged.stage_bytes(&report, b"new report").unwrap();
        let e = staged
            .stage(&csv, |_| Err(io::Error::other("disk on fire")))
            .unwrap_err();
        assert!(e.to_string().ends_with("disk on fire"), "{e}");
        drop(staged);
        assert_eq!(fs::read(&report).unwrap(), b"old report");
        assert_eq!(files_left(), ["r.csv", "r.json"]);
        // And when every one can be made, all are replaced.
        let mut staged = Staged::new();
        staged.stage_bytes(&report, b"new report").unwrap();
        staged.stage_bytes(&csv, b"new csv").unwrap();
        staged.commit().unwrap();
        assert_eq!(fs::read(&report).unwrap(), b"new report");
        assert_eq!(fs::read(&csv).unwrap(), b"new csv");
    }

    #[test]
    fn a_socket_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.sock");
        let _listener = std::os::unix::net::UnixListener::bind(&p).unwrap();
        let e = check_writable(&p).unwrap_err().to_string();
        assert_eq!(
            e,
            format!(
                "{}: cannot write: is a socket (only regular files, character devices and FIFOs are written)",
                p.display()
            )
        );
        assert!(write_file_atomic(&p, b"x").is_err());
        assert!(fs::symlink_metadata(&p).unwrap().file_type().is_socket());
        assert_eq!(entries(dir.path()), ["s.sock"]);
    }

    #[test]
    fn a_block_device_is_refused() {
        let dir = tempfile::tempdir().unwrap();
        // An unused loop device number, in the test's own directory.
        let Some(p) = mknod(&dir.path().join("blk"), "b", 7, 250) else {
            eprintln!("skipped: cannot make a block device here (not root)");
            return;
        };
        let e = check_writable(&p).unwrap_err().to_string();
        assert!(e.ends_with("cannot write: is a block device (only regular files, character devices and FIFOs are written)"), "{e}");
        assert!(write_file_atomic(&p, b"x").is_err());
        assert!(
            fs::symlink_metadata(&p)
                .unwrap()
                .file_type()
                .is_block_device()
        );
        assert_eq!(entries(dir.path()), ["blk"]);
    }
}
