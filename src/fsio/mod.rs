//! The one guarded path for every file phongmix reads or writes.
//!
//! Reading ([`read_regular`]) opens without blocking, refuses anything that
//! is not a regular file (FIFOs, devices, sockets, folders) and caps the
//! bytes read before reading them. Writing ([`Writer`]) creates an exclusive
//! temporary file with a short random name beside the destination, keeps the
//! replaced file's mode and owner, follows a symbolic link to the file it
//! names, refuses non-regular destinations, and makes every step durable in
//! order: file fsync → rename → folder fsync. A set of files is staged whole
//! before any of them replaces an old one.
//!
//! Messages show paths through [`shown`]: control characters escaped, very
//! long paths shortened.

mod display;
mod error;
mod policy;
mod read;
mod write;

pub use display::shown;
pub use error::FileError;
pub use policy::inside_folder_of;
pub use read::{MAX_PRESET_BYTES, open_regular, read_capped, read_capped_into, read_regular};
pub use write::{Op, Writer, resolve_destination};
pub(crate) use write::{folder, remove_stale_temporaries};
