//! Output files that are whole or absent. Each is written under a temporary name beside its
//! own, `<name>.part`, then flushed to the disk and renamed onto its name; when anything
//! fails the part is removed, so a full disk leaves neither an empty nor a cut-off file
//! that looks finished. Errors name the file and the system's reason, e.g. `out/fold.obj:
//! No space left on device (os error 28)`.

use std::ffi::OsString;
use std::fs::File;
use std::io::{self, BufWriter, Seek, SeekFrom, Write};
use std::path::{Path, PathBuf};

/// A file that could not be written: its path and the reason.
#[derive(Debug, thiserror::Error)]
#[error("{}: {source}", path.display())]
pub struct WriteError {
    /// The file (its final name, not the part's).
    pub path: PathBuf,
    /// What the system said.
    #[source]
    pub source: io::Error,
}

/// The temporary name `path` is written under: `<name>.part` in the same directory.
pub fn part_path(path: &Path) -> PathBuf {
    let mut name = path.file_name().map_or_else(OsString::new, OsString::from);
    name.push(".part");
    path.with_file_name(name)
}

/// Where an output's bytes go: its part file, or in tests a stand-in that fails.
pub(crate) trait Disk: Write + Seek + Send {
    /// Flushes what the system holds to the storage device.
    fn sync(&mut self) -> io::Result<()>;
}

impl Disk for File {
    fn sync(&mut self) -> io::Result<()> {
        self.sync_all()
    }
}

/// A file being written under its part name. [`Output::commit`] renames it onto its name;
/// dropped uncommitted (after an error), it removes the part.
pub struct Output {
    path: PathBuf,
    part: PathBuf,
    writer: Option<BufWriter<Box<dyn Disk>>>,
    committed: bool,
}

impl Output {
    /// Creates the part file of `path` (replacing a stale one).
    ///
    /// # Errors
    /// [`WriteError`] naming `path` when the part cannot be created.
    pub fn create(path: &Path) -> Result<Output, WriteError> {
        Output::create_with(path, |f| Box::new(f))
    }

    /// As [`Output::create`], with the part file wrapped by `wrap`.
    pub(crate) fn create_with(
        path: &Path,
        wrap: impl FnOnce(File) -> Box<dyn Disk>,
    ) -> Result<Output, WriteError> {
        let part = part_path(path);
        let file = File::create(&part).map_err(|source| WriteError {
            path: path.to_path_buf(),
            source,
        })?;
        Ok(Output {
            path: path.to_path_buf(),
            part,
            writer: Some(BufWriter::new(wrap(file))),
            committed: false,
        })
    }

    /// The final name.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// `source` as the error of this file.
    pub fn error(&self, source: io::Error) -> WriteError {
        WriteError {
            path: self.path.clone(),
            source,
        }
    }

    /// Flushes the file to the disk, closes it and renames it onto its name.
    ///
    /// # Errors
    /// [`WriteError`] when flushing, syncing or renaming fails; the part is removed then.
    pub fn commit(mut self) -> Result<(), WriteError> {
        let closed = self.close();
        closed
            .and_then(|()| std::fs::rename(&self.part, &self.path))
            .map_err(|e| self.error(e))?;
        self.committed = true;
        Ok(())
    }

    /// Flushes, syncs and closes the part file.
    fn close(&mut self) -> io::Result<()> {
        let mut disk = self
            .writer
            .take()
            .ok_or_else(closed)?
            .into_inner()
            .map_err(io::IntoInnerError::into_error)?;
        disk.sync()
    }

    fn writer(&mut self) -> io::Result<&mut BufWriter<Box<dyn Disk>>> {
        self.writer.as_mut().ok_or_else(closed)
    }
}

fn closed() -> io::Error {
    io::Error::other("the file is already closed")
}

impl Drop for Output {
    fn drop(&mut self) {
        // Closed first: Windows removes no open file.
        drop(self.writer.take());
        if !self.committed {
            let _ = std::fs::remove_file(&self.part);
        }
    }
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
        self.writer()?.write(buf)
    }

    fn flush(&mut self) -> io::Result<()> {
        self.writer()?.flush()
    }
}

impl Seek for Output {
    fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
        self.writer()?.seek(pos)
    }
}

/// Writes `path` whole with `fill`, as [`Output`] does.
///
/// # Errors
/// [`WriteError`] naming `path` with the system's reason; nothing is left at `path` (or
/// what was there stays).
pub fn write_whole(
    path: &Path,
    fill: impl FnOnce(&mut Output) -> io::Result<()>,
) -> Result<(), WriteError> {
    write_into(Output::create(path)?, fill)
}

/// Writes `mesh` to `path` as an indented FOLD document, whole or not at all.
///
/// # Errors
/// A message naming `path`: what the document cannot hold, or the system's reason.
pub fn write_fold(
    path: &Path,
    mesh: &fold_mesh::Mesh,
    opts: &fold_mesh::fold_format::ExportOptions,
) -> Result<(), String> {
    let text = fold_mesh::fold_format::to_string_pretty(mesh, opts)
        .map_err(|e| format!("{}: {e}", path.display()))?;
    write_whole(path, |w| w.write_all(text.as_bytes())).map_err(|e| e.to_string())
}

/// Fills `out` and commits it.
pub(crate) fn write_into(
    mut out: Output,
    fill: impl FnOnce(&mut Output) -> io::Result<()>,
) -> Result<(), WriteError> {
    match fill(&mut out) {
        Ok(()) => out.commit(),
        Err(e) => Err(out.error(e)),
    }
}

#[cfg(test)]
pub(crate) mod tests {
    use super::*;

    /// A part file that takes `left` bytes, then fails as a full disk does.
    pub(crate) struct FullAfter {
        file: File,
        left: usize,
    }

    impl FullAfter {
        pub(crate) fn wrap(left: usize) -> impl FnOnce(File) -> Box<dyn Disk> {
            move |file| Box::new(FullAfter { file, left })
        }
    }

    /// The reason a full disk gives.
    pub(crate) fn no_space() -> String {
        io::Error::from_raw_os_error(28).to_string()
    }

    impl Write for FullAfter {
        fn write(&mut self, buf: &[u8]) -> io::Result<usize> {
            if self.left == 0 {
                return Err(io::Error::from_raw_os_error(28));
            }
            let n = buf.len().min(self.left);
            self.left -= n;
            self.file.write(&buf[..n])
        }

        fn flush(&mut self) -> io::Result<()> {
            self.file.flush()
        }
    }

    impl Seek for FullAfter {
        fn seek(&mut self, pos: SeekFrom) -> io::Result<u64> {
            self.file.seek(pos)
        }
    }

    impl Disk for FullAfter {
        fn sync(&mut self) -> io::Result<()> {
            self.file.sync_all()
        }
    }

    /// A fresh directory for one test.
    pub(crate) fn temp(name: &str) -> PathBuf {
        let d = std::env::temp_dir().join(format!("shellfold-files-{name}-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(&d).unwrap();
        d
    }

    /// The names in `dir`, sorted.
    pub(crate) fn names(dir: &Path) -> Vec<String> {
        let mut v: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
            .collect();
        v.sort();
        v
    }

    #[test]
    fn a_file_appears_whole_under_its_name_and_only_when_committed() {
        let dir = temp("whole");
        let path = dir.join("a.obj");
        let mut out = Output::create(&path).unwrap();
        out.write_all(b"v 0 0 0\n").unwrap();
        assert_eq!(names(&dir), ["a.obj.part"]);
        out.commit().unwrap();
        assert_eq!(names(&dir), ["a.obj"]);
        assert_eq!(std::fs::read(&path).unwrap(), b"v 0 0 0\n");
        // Rewriting replaces it whole.
        write_whole(&path, |w| w.write_all(b"v 1 1 1\n")).unwrap();
        assert_eq!(std::fs::read(&path).unwrap(), b"v 1 1 1\n");
        assert_eq!(part_path(&path), dir.join("a.obj.part"));
    }

    #[test]
    fn a_full_disk_names_the_file_and_the_reason_and_leaves_nothing() {
        let dir = temp("full");
        let path = dir.join("a.obj");
        // Fails inside the buffer's flush at commit, and while writing past the buffer.
        for (left, size) in [(10, 100), (0, 10), (5000, 100_000)] {
            let out = Output::create_with(&path, FullAfter::wrap(left)).unwrap();
            let e = write_into(out, |w| w.write_all(&vec![b'x'; size])).unwrap_err();
            let msg = e.to_string();
            assert!(msg.starts_with(&path.display().to_string()), "{msg}");
            assert!(msg.ends_with(&no_space()), "{msg}");
            #[cfg(target_os = "linux")]
            assert!(
                msg.contains("No space left on device (os error 28)"),
                "{msg}"
            );
            assert!(names(&dir).is_empty(), "{left}/{size}: {:?}", names(&dir));
        }
        // What was there before stays.
        std::fs::write(&path, b"old").unwrap();
        let out = Output::create_with(&path, FullAfter::wrap(1)).unwrap();
        assert!(write_into(out, |w| w.write_all(&[0; 64])).is_err());
        assert_eq!(names(&dir), ["a.obj"]);
        assert_eq!(std::fs::read(&path).unwrap(), b"old");
    }

    #[test]
    fn a_part_that_cannot_be_created_names_the_file() {
        let dir = temp("nodir");
        let path = dir.join("missing").join("a.png");
        let e = write_whole(&path, |_| Ok(())).unwrap_err().to_string();
        assert!(e.starts_with(&path.display().to_string()), "{e}");
        #[cfg(target_os = "linux")]
        assert!(e.ends_with("No such file or directory (os error 2)"), "{e}");
    }
}
