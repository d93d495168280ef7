//! Standard output and error that never panic: a full device or a failed write is recorded
//! and reported once at exit (non-zero), a closed pipe ends the program quietly (SIGPIPE).

use std::fmt::Arguments;
use std::io::Write;
use std::sync::Mutex;

/// The first error writing standard output, if any.
static FAILED: Mutex<Option<std::io::Error>> = Mutex::new(None);

fn failed() -> std::sync::MutexGuard<'static, Option<std::io::Error>> {
    FAILED.lock().unwrap_or_else(|e| e.into_inner())
}

/// Write to standard output; after the first failure nothing more is written.
pub fn write(args: Arguments<'_>) {
    let mut first = failed();
    if first.is_some() {
        return;
    }
    if let Err(e) = std::io::stdout().lock().write_fmt(args) {
        *first = Some(e);
    }
}

/// Write to standard error, ignoring failure (there is nowhere left to say it).
pub fn error(args: Arguments<'_>) {
    let _ = std::io::stderr().lock().write_fmt(args);
}

/// Flush standard output; the first write error of the run, if any.
pub fn finish() -> Option<std::io::Error> {
    let flushed = std::io::stdout().lock().flush();
    let mut first = failed();
    match (first.take(), flushed) {
        (Some(e), _) | (None, Err(e)) => Some(e),
        (None, Ok(())) => None,
    }
}

/// `println!` that records a failure instead of panicking.
#[macro_export]
macro_rules! outln {
    () => { $crate::out::write(format_args!("\n")) };
    ($($arg:tt)*) => { $crate::out::write(format_args!("{}\n", format_args!($($arg)*))) };
}

/// `print!` that records a failure instead of panicking.
#[macro_export]
macro_rules! out {
    ($($arg:tt)*) => { $crate::out::write(format_args!($($arg)*)) };
}

/// `eprintln!` that never panics.
#[macro_export]
macro_rules! errln {
    ($($arg:tt)*) => { $crate::out::error(format_args!("{}\n", format_args!($($arg)*))) };
}
