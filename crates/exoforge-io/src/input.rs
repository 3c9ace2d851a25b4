//! Bounded reading of input files: every reader in this crate (and the catalog's import) opens
//! its file here, so that a device that never ends (`/dev/zero`, `/dev/urandom`), a FIFO or a
//! directory gives a clear error naming the file instead of reading until memory runs out.
//!
//! Rules: the path must be a regular file (after following symlinks); at most
//! [`MAX_INPUT_BYTES`] are read (checked on the metadata and again while reading, for a file
//! that grows); text files must be UTF-8 (a leading byte-order mark is removed).

use std::io::Read;
use std::path::Path;

/// Largest input file read (256 MiB): far above any motion, model, table or catalog file (the
/// largest bundled file is a few MB), far below the memory of a small machine.
pub const MAX_INPUT_BYTES: u64 = 256 * 1024 * 1024;

/// Why an input file could not be read; every variant names the file.
#[derive(Debug, thiserror::Error)]
pub enum InputError {
    /// The operating system refused to open or read it.
    #[error("{file}: cannot read: {source}")]
    Io {
        /// The path as given.
        file: String,
        /// The operating system's error.
        #[source]
        source: std::io::Error,
    },
    /// The path is a directory, device, FIFO or socket.
    #[error("{file}: not a regular file ({kind}); give a file")]
    NotRegular {
        /// The path as given.
        file: String,
        /// What it is instead, e.g. "a directory", "a character device".
        kind: &'static str,
    },
    /// The file is larger than [`MAX_INPUT_BYTES`].
    #[error("{file}: {size} bytes; allowed at most {MAX_INPUT_BYTES} bytes (256 MiB)")]
    TooLarge {
        /// The path as given.
        file: String,
        /// Its size (bytes), from the metadata or as read.
        size: u64,
    },
    /// The file is not valid UTF-8.
    #[error("{file} line {line}: not UTF-8 text (save the file as UTF-8)")]
    NotUtf8 {
        /// The file's name.
        file: String,
        /// 1-based line of the first invalid byte.
        line: u64,
    },
}

fn kind_of(meta: &std::fs::Metadata) -> &'static str {
    let t = meta.file_type();
    if t.is_dir() {
        return "a directory";
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if t.is_char_device() {
            return "a character device";
        }
        if t.is_block_device() {
            return "a block device";
        }
        if t.is_fifo() {
            return "a FIFO";
        }
        if t.is_socket() {
            return "a socket";
        }
    }
    "not a regular file"
}

/// The bytes of the regular file `path`, at most [`MAX_INPUT_BYTES`].
pub fn read_bytes(path: &Path) -> Result<Vec<u8>, InputError> {
    let file = path.display().to_string();
    let io = |source| InputError::Io {
        file: file.clone(),
        source,
    };
    let meta = std::fs::metadata(path).map_err(io)?;
    if !meta.is_file() {
        return Err(InputError::NotRegular {
            kind: kind_of(&meta),
            file,
        });
    }
    if meta.len() > MAX_INPUT_BYTES {
        return Err(InputError::TooLarge {
            file,
            size: meta.len(),
        });
    }
    let handle = std::fs::File::open(path).map_err(io)?;
    let mut bytes = Vec::with_capacity(meta.len() as usize);
    handle
        .take(MAX_INPUT_BYTES + 1)
        .read_to_end(&mut bytes)
        .map_err(io)?;
    if bytes.len() as u64 > MAX_INPUT_BYTES {
        return Err(InputError::TooLarge {
            file,
            size: bytes.len() as u64,
        });
    }
    Ok(bytes)
}

/// `bytes` as UTF-8 text without a leading byte-order mark; `file` names it in the error,
/// which gives the line of the first invalid byte.
pub fn utf8_text(file: &str, bytes: Vec<u8>) -> Result<String, InputError> {
    let bytes = match bytes.strip_prefix(b"\xEF\xBB\xBF") {
        Some(rest) => rest.to_vec(),
        None => bytes,
    };
    String::from_utf8(bytes).map_err(|e| {
        let valid = e.utf8_error().valid_up_to();
        let line = 1 + e.as_bytes()[..valid]
            .iter()
            .filter(|&&b| b == b'\n')
            .count() as u64;
        InputError::NotUtf8 {
            file: file.to_string(),
            line,
        }
    })
}

/// The text of the regular file `path` ([`read_bytes`], then [`utf8_text`]).
pub fn read_text(path: &Path) -> Result<String, InputError> {
    let bytes = read_bytes(path)?;
    utf8_text(&path.display().to_string(), bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn devices_directories_and_fifos_are_refused_by_name() {
        #[cfg(unix)]
        {
            let e = read_bytes(Path::new("/dev/zero")).unwrap_err().to_string();
            assert!(
                e.contains("/dev/zero") && e.contains("character device"),
                "{e}"
            );
        }
        let dir = std::env::temp_dir();
        let e = read_text(&dir).unwrap_err().to_string();
        assert!(e.contains("directory"), "{e}");
        let e = read_text(Path::new("/no/such/file.csv"))
            .unwrap_err()
            .to_string();
        assert!(e.contains("/no/such/file.csv"), "{e}");
    }

    #[test]
    fn text_is_utf8_without_bom_and_bad_bytes_name_the_line() {
        assert_eq!(
            utf8_text("f", b"\xEF\xBB\xBFa,b\n".to_vec()).unwrap(),
            "a,b\n"
        );
        let e = utf8_text("f.csv", b"a\nb\n\xff\n".to_vec())
            .unwrap_err()
            .to_string();
        assert!(e.contains("f.csv line 3"), "{e}");
    }
}
