//! Reading an input file whole: only a regular file, and not beyond a size a chart can
//! have. A device (`/dev/zero`), a pipe or a socket given as a scenario or a chart was read
//! for ever, or until memory ran out; a folder fails at once anyway, but is named so.

use std::fs::File;
use std::io::{self, Read};
use std::path::Path;

/// The largest input file read, bytes (4 GiB): the whole world's coastline data set is
/// 107 MB.
pub const MAX_INPUT_BYTES: u64 = 4 << 30;

/// The bytes of the regular file at `path` (symbolic links followed).
///
/// # Errors
/// The file cannot be opened or read, is not a regular file (a folder, a device, a pipe,
/// a socket: [`io::ErrorKind::InvalidInput`]), or is larger than [`MAX_INPUT_BYTES`]
/// ([`io::ErrorKind::FileTooLarge`]).
pub fn read_input(path: &Path) -> io::Result<Vec<u8>> {
    // Looked at before it is opened: opening a pipe waits for a writer.
    regular(&std::fs::metadata(path)?)?;
    let file = File::open(path)?;
    let meta = file.metadata()?;
    regular(&meta)?;
    if meta.len() > MAX_INPUT_BYTES {
        return Err(io::Error::new(
            io::ErrorKind::FileTooLarge,
            format!(
                "{} bytes, more than the {} GiB an input may have",
                meta.len(),
                MAX_INPUT_BYTES >> 30
            ),
        ));
    }
    let mut bytes = Vec::with_capacity(usize::try_from(meta.len()).unwrap_or(0));
    // The file may grow while it is read: no more than the limit is taken.
    file.take(MAX_INPUT_BYTES + 1).read_to_end(&mut bytes)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(io::Error::new(
            io::ErrorKind::FileTooLarge,
            format!(
                "grew past the {} GiB an input may have",
                MAX_INPUT_BYTES >> 30
            ),
        ));
    }
    Ok(bytes)
}

/// An error unless `meta` is a regular file's.
fn regular(meta: &std::fs::Metadata) -> io::Result<()> {
    if meta.is_file() {
        return Ok(());
    }
    let what = if meta.is_dir() {
        "a folder"
    } else {
        "a device, a pipe or a socket"
    };
    Err(io::Error::new(
        io::ErrorKind::InvalidInput,
        format!("not a regular file ({what})"),
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_regular_file_is_read_and_a_device_or_folder_refused() {
        let dir = tempfile::tempdir().unwrap();
        let p = dir.path().join("s.toml");
        std::fs::write(&p, b"name = \"x\"").unwrap();
        assert_eq!(read_input(&p).unwrap(), b"name = \"x\"");
        let e = read_input(dir.path()).unwrap_err();
        assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
        assert_eq!(e.to_string(), "not a regular file (a folder)");
        #[cfg(unix)]
        {
            let e = read_input(Path::new("/dev/zero")).unwrap_err();
            assert_eq!(e.kind(), io::ErrorKind::InvalidInput);
            assert_eq!(
                e.to_string(),
                "not a regular file (a device, a pipe or a socket)"
            );
        }
    }
}
