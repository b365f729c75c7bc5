//! The C boundary to a DISCON controller library: loading a private image of it, calling
//! `DISCON`, and finding this FMU's own file. Every `unsafe` of the crate is in this module.
//!
//! # One image per instance
//! A DISCON library (ROSCO's `libdiscon.so` is Fortran) keeps all controller state in static
//! memory, so one loaded image is one controller; the dynamic loader hands the same image to a
//! second `dlopen` of the same file. Each [`Discon`] therefore loads its own copy: the library
//! is copied to a file of a unique name in the temporary directory (or, where that does not
//! allow loading code, beside the library), loaded from there, and the file is removed at once
//! (the mapping stays). The loader tells images apart by file (device
//! and inode) and by the name asked for, so each copy is a separate image with its own static
//! memory.
//!
//! The copy's own dependencies (ROSCO's wheel ships `libgfortran` in `rosco.libs`, found
//! through an `RPATH` of `$ORIGIN/../../rosco.libs`) would not be found from the temporary
//! directory, so the original file is loaded first and kept loaded, never called: its
//! dependencies are then in the process, and the copy's `NEEDED` entries resolve to them by
//! their `SONAME`. These shared runtime libraries (libgfortran, libm) are thread-safe.
//!
//! # Threads
//! Instances may run in different threads. A controller's first call reads its parameter
//! file through the shared Fortran runtime, which hands out I/O unit numbers process-wide;
//! first and final calls are serialised by one process-wide lock ([`FILE_CALLS`]) so that two
//! controllers never open files at the same moment. Other calls of different images run in
//! parallel. Two FMU binaries in one process (two unpacked copies of Controller.fmu, or its
//! FMI 2.0 and FMI 3.0 builds) have a [`FILE_CALLS`] each but share the one Fortran runtime
//! (the dynamic loader loads a library of the same name once), and gfortran aborts the process
//! when one file is opened in two units at once; so those calls also take an exclusive lock on
//! one file in the temporary directory ([`FILE_CALLS_LOCK`]), which every binary shares.

use std::ffi::{c_char, c_int, c_void, CString};
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Mutex;

use crate::swap::{Swap, MSG_CAPACITY};

/// `void DISCON(float *avrSWAP, int *aviFAIL, const char *accINFILE, const char *avcOUTNAME,
/// char *avcMSG)`, the Bladed-style entry point.
type DisconFn = unsafe extern "C" fn(*mut f32, *mut i32, *const c_char, *const c_char, *mut c_char);

/// Serialises the calls that open or close files (status 0 and −1) across all instances.
static FILE_CALLS: Mutex<()> = Mutex::new(());

/// The file every Controller binary locks (exclusively, `flock`) around the calls that
/// open or close files, in [`std::env::temp_dir`]: one lock across all binaries of the process.
pub const FILE_CALLS_LOCK: &str = "controller-discon-file-calls.lock";

/// The lock on [`FILE_CALLS_LOCK`], held while the returned file lives (closing it releases the
/// lock); `None` when the file cannot be opened or locked, and then only [`FILE_CALLS`] holds.
fn lock_file_calls() -> Option<std::fs::File> {
    let f = std::fs::OpenOptions::new()
        .create(true)
        .truncate(false)
        .write(true)
        .open(std::env::temp_dir().join(FILE_CALLS_LOCK))
        .ok()?;
    lock_exclusive(&f).then_some(f)
}

/// `flock(fd, LOCK_EX)`: blocks until this open file holds the exclusive lock; whether it does.
/// (`File::lock` does this from Rust 1.89, above this crate's minimum Rust version.)
#[cfg(unix)]
fn lock_exclusive(f: &std::fs::File) -> bool {
    use std::os::fd::AsRawFd;
    extern "C" {
        fn flock(fd: c_int, operation: c_int) -> c_int;
    }
    const LOCK_EX: c_int = 2;
    loop {
        // SAFETY: `flock` only takes a lock on the open file `f`, which lives for the call.
        if unsafe { flock(f.as_raw_fd(), LOCK_EX) } == 0 {
            return true;
        }
        if std::io::Error::last_os_error().kind() != std::io::ErrorKind::Interrupted {
            return false;
        }
    }
}

/// No file lock where `flock` is not available: only [`FILE_CALLS`] holds.
#[cfg(not(unix))]
fn lock_exclusive(_: &std::fs::File) -> bool {
    false
}

/// Counter for unique names of the private copies.
static COPIES: AtomicU64 = AtomicU64::new(0);

/// The outcome of one `DISCON` call.
#[derive(Debug, Clone, PartialEq)]
pub struct CallResult {
    /// `aviFAIL` as the controller set it (< 0: error).
    pub fail: i32,
    /// `avcMSG` as the controller wrote it, up to its NUL, trimmed.
    pub message: String,
}

/// A private image of a DISCON library, ready to call.
pub struct Discon {
    /// The `DISCON` function of `image`.
    func: DisconFn,
    /// The private copy, kept loaded while `func` may be called; unloaded on drop (before
    /// `_anchor`: fields drop in declaration order).
    _image: libloading::Library,
    /// The original file, loaded only so that its dependencies stay in the process.
    _anchor: libloading::Library,
    /// `accINFILE`.
    infile: CString,
    /// `avcOUTNAME`.
    outname: CString,
    /// The library path, for messages.
    path: PathBuf,
}

impl std::fmt::Debug for Discon {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Discon")
            .field("path", &self.path)
            .finish_non_exhaustive()
    }
}

fn load(path: &Path) -> Result<libloading::Library, String> {
    // SAFETY: loading runs the library's initialisers. A DISCON library's are those of its
    // language runtime (Fortran module data, libgfortran's own setup), which have no
    // preconditions on the caller. The path names a regular file (checked by the caller).
    unsafe { libloading::Library::new(path) }
        .map_err(|e| format!("cannot load {}: {e}", path.display()))
}

/// Copy `library` to a file of a unique name, load the copy and remove the file. The
/// temporary directory comes first; where it does not allow loading code (mounted `noexec`),
/// the library's own directory (an FMU's unpacked `resources/`).
fn private_image(library: &Path) -> Result<libloading::Library, String> {
    let stem = library
        .file_stem()
        .map(|s| s.to_string_lossy().into_owned())
        .unwrap_or_else(|| "discon".into());
    let mut dirs = vec![std::env::temp_dir()];
    if let Some(d) = library.parent() {
        dirs.push(d.to_path_buf());
    }
    let mut errors = Vec::new();
    for dir in dirs {
        let n = COPIES.fetch_add(1, Ordering::Relaxed);
        let nanos = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map(|d| d.subsec_nanos())
            .unwrap_or(0);
        let copy = dir.join(format!(".{stem}-{}-{n}-{nanos}.so", std::process::id()));
        if let Err(e) = std::fs::copy(library, &copy) {
            errors.push(format!("cannot copy it to {}: {e}", copy.display()));
            continue;
        }
        let image = load(&copy);
        let _ = std::fs::remove_file(&copy);
        match image {
            Ok(image) => return Ok(image),
            Err(e) => errors.push(e),
        }
    }
    Err(format!(
        "cannot load a private image of {} (one per instance): {}",
        library.display(),
        errors.join("; ")
    ))
}

impl Discon {
    /// Load a private image of the DISCON library at `library` that will read its parameters
    /// from `infile` (ROSCO: `DISCON.IN`) and name its output files after `outname`.
    pub fn load(library: &Path, infile: &Path, outname: &str) -> Result<Discon, String> {
        if !library.is_file() {
            return Err(format!(
                "controller library {} does not exist or is not a file",
                library.display()
            ));
        }
        if !infile.is_file() {
            return Err(format!(
                "controller parameter file {} does not exist or is not a file",
                infile.display()
            ));
        }
        let infile_c = CString::new(infile.to_string_lossy().as_bytes()).map_err(|_| {
            format!(
                "parameter file path {} contains a NUL byte",
                infile.display()
            )
        })?;
        let outname_c =
            CString::new(outname).map_err(|_| "output name contains a NUL byte".to_string())?;
        let anchor = load(library)?;
        let image = private_image(library)?;
        // SAFETY: `DISCON` is declared by the Bladed interface with exactly the signature of
        // `DisconFn` (ROSCO: `BIND(C, NAME='DISCON')` with a REAL(C_FLOAT) array, an
        // INTEGER(C_INT) and three C_CHAR strings). The pointer is used only while the image is
        // loaded: both live in the same `Discon`, and the image is dropped after the last call.
        let func: DisconFn = unsafe { image.get::<DisconFn>(b"DISCON\0") }
            .map(|s| *s)
            .map_err(|e| format!("{} has no function DISCON: {e}", library.display()))?;
        Ok(Discon {
            func,
            _image: image,
            _anchor: anchor,
            infile: infile_c,
            outname: outname_c,
            path: library.to_path_buf(),
        })
    }

    /// The library this image was copied from.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// Call `DISCON` once with `swap` (record 1 the status); the controller writes its demands
    /// into `swap`. Errors are returned, not panics: a controller that reports `aviFAIL < 0`
    /// gives `Ok` with that flag, for the caller to judge.
    pub fn call(&mut self, swap: &mut Swap) -> CallResult {
        let status = swap.get(crate::swap::STATUS);
        let _guard = if status <= 0.0 {
            let in_image = FILE_CALLS.lock().unwrap_or_else(|p| p.into_inner());
            Some((in_image, lock_file_calls()))
        } else {
            None
        };
        let mut fail: i32 = 0;
        let mut msg = [0 as c_char; MSG_CAPACITY];
        // The controller may write up to record 49 (MSG_MAX_CHARS = 500) characters and a NUL.
        debug_assert!((crate::swap::MSG_MAX_CHARS as usize) < MSG_CAPACITY);
        // SAFETY: `swap.0` has `swap::SIZE` (500) records, as many as ROSCO's own Python
        // interface passes, and ROSCO reads and writes records below that; `fail` is a valid
        // i32; `infile` and `outname` are NUL-terminated and their lengths are in records 50
        // and 51; `msg` has room for the record-49 limit plus a NUL. `&mut self` gives this
        // image to one thread at a time, and `func` belongs to the still loaded `_image`.
        unsafe {
            (self.func)(
                swap.0.as_mut_ptr(),
                &mut fail,
                self.infile.as_ptr(),
                self.outname.as_ptr(),
                msg.as_mut_ptr(),
            );
        }
        let bytes: Vec<u8> = msg
            .iter()
            .take_while(|&&c| c != 0)
            .map(|&c| c as u8)
            .collect();
        CallResult {
            fail,
            message: String::from_utf8_lossy(&bytes).trim().to_string(),
        }
    }

    /// The image's handle, to tell two images apart in tests.
    pub fn image_id(&self) -> usize {
        self.func as usize
    }
}

/// `Dl_info` of `<dlfcn.h>`.
#[repr(C)]
struct DlInfo {
    dli_fname: *const c_char,
    dli_fbase: *mut c_void,
    dli_sname: *const c_char,
    dli_saddr: *mut c_void,
}

extern "C" {
    fn dladdr(addr: *const c_void, info: *mut DlInfo) -> c_int;
}

/// The file of the shared object (or executable) that contains this function: inside an FMU,
/// `<fmu>/binaries/<platform>/Controller.so`.
pub fn this_object_file() -> Option<PathBuf> {
    let mut info = DlInfo {
        dli_fname: std::ptr::null(),
        dli_fbase: std::ptr::null_mut(),
        dli_sname: std::ptr::null(),
        dli_saddr: std::ptr::null_mut(),
    };
    let addr = this_object_file as *const c_void;
    // SAFETY: `dladdr` only reads the loader's tables for `addr`, an address of this
    // function, and writes `info`, a valid `Dl_info`.
    let found = unsafe { dladdr(addr, &mut info) };
    if found == 0 || info.dli_fname.is_null() {
        return None;
    }
    // SAFETY: `dli_fname` is a NUL-terminated string owned by the loader, valid while the
    // object is loaded (it contains this code, so it is); it is copied at once.
    let name = unsafe { std::ffi::CStr::from_ptr(info.dli_fname) };
    let path = PathBuf::from(name.to_string_lossy().into_owned());
    std::fs::canonicalize(&path).ok().or(Some(path))
}
