//! Standard output as the Unix tools treat it. A reader that closes the pipe early
//! (`hatbox list | head -1`) is not an error: the rest of the output is dropped and the
//! command still ends with its verdict's exit code. Any other write error (a full disk,
//! `> /dev/full`) is an error, exit 2, because output the user asked for was lost.
//!
//! Rust ignores SIGPIPE, so a write to a closed pipe returns `BrokenPipe` instead of killing
//! the process; `println!` would then panic (exit 101). Every command prints through
//! [`say!`](crate::cli::say) instead.

use std::io::{ErrorKind, Write};
use std::sync::atomic::{AtomicBool, Ordering};

static READER_GONE: AtomicBool = AtomicBool::new(false);

/// Writes `text` to standard output and flushes it. `Ok` when written or when the reader has
/// gone; `Err` naming standard output for any other failure.
pub fn write(text: &str) -> anyhow::Result<()> {
    if READER_GONE.load(Ordering::Relaxed) {
        return Ok(());
    }
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|()| out.flush()) {
        Ok(()) => Ok(()),
        Err(e) if e.kind() == ErrorKind::BrokenPipe => {
            READER_GONE.store(true, Ordering::Relaxed);
            Ok(())
        }
        Err(e) => Err(anyhow::anyhow!("standard output: {e}")),
    }
}

/// `println!` that returns the write error with `?` instead of panicking (see the module doc).
macro_rules! say {
    () => { $crate::cli::stdout::write("\n")? };
    ($($arg:tt)*) => { $crate::cli::stdout::write(&format!("{}\n", format_args!($($arg)*)))? };
}

/// `print!` counterpart of [`say!`].
macro_rules! say_raw {
    ($($arg:tt)*) => { $crate::cli::stdout::write(&format!($($arg)*))? };
}

pub(crate) use say;
pub(crate) use say_raw;
