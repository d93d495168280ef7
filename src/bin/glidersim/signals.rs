//! Process policy of the command line: SIGINT, SIGTERM, SIGHUP and SIGQUIT remove the
//! outputs being written and exit with 128 + the signal number; SIGPIPE ends quietly.

use std::io::Read;
use std::os::fd::FromRawFd;
use std::sync::atomic::{AtomicI32, Ordering};
use std::sync::OnceLock;

static PIPE: AtomicI32 = AtomicI32::new(-1);

/// A search that the first SIGINT stops (it then returns its best so far) instead of ending
/// the process; a second signal ends it as any other.
static STOP_ON_INTERRUPT: OnceLock<glidersim::tools::Control> = OnceLock::new();

/// Let the first SIGINT stop this search instead of ending the process.
pub fn stop_on_first_interrupt(control: glidersim::tools::Control) {
    let _ = STOP_ON_INTERRUPT.set(control);
}

/// The handler only writes the signal number to a pipe: all it may do safely.
extern "C" fn on_signal(sig: libc::c_int) {
    let fd = PIPE.load(Ordering::Relaxed);
    let byte = sig as u8;
    // SAFETY: write(2) and errno are async-signal-safe; errno is restored for the
    // interrupted code.
    unsafe {
        let errno = *libc::__errno_location();
        libc::write(fd, (&byte as *const u8).cast(), 1);
        *libc::__errno_location() = errno;
    }
}

/// Install the handlers and the thread that acts on them (before any other thread starts).
pub fn install() {
    // A closed pipe (`glidersim fly ... | head`) ends the program quietly, as for any Unix
    // filter, instead of an error in the middle of printing.
    // SAFETY: restoring the default disposition of SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
    let mut fds = [0; 2];
    // SAFETY: plain libc calls on valid pointers; the handler only uses the pipe.
    unsafe {
        if libc::pipe(fds.as_mut_ptr()) != 0 {
            return;
        }
        libc::fcntl(fds[0], libc::F_SETFD, libc::FD_CLOEXEC);
        libc::fcntl(fds[1], libc::F_SETFD, libc::FD_CLOEXEC);
    }
    PIPE.store(fds[1], Ordering::Relaxed);
    // SAFETY: fds[0] is a new descriptor owned by nothing else.
    let mut reader = unsafe { std::fs::File::from_raw_fd(fds[0]) };
    let spawned = std::thread::Builder::new()
        .name("glidersim-signals".into())
        .spawn(move || {
            let mut sig = [0u8];
            if reader.read_exact(&mut sig).is_err() {
                return;
            }
            if i32::from(sig[0]) == libc::SIGINT {
                if let Some(control) = STOP_ON_INTERRUPT.get() {
                    control.stop();
                    eprintln!("glidersim: interrupted: stopping the search after the candidates in flight (Ctrl-C again to abort)");
                    if reader.read_exact(&mut sig).is_err() {
                        return;
                    }
                }
            }
            // Held until exit: no temporary is created or renamed after this.
            let _held = glidersim::io::abandon_outputs();
            std::process::exit(128 + i32::from(sig[0]));
        });
    if spawned.is_err() {
        return;
    }
    for sig in [libc::SIGINT, libc::SIGTERM, libc::SIGHUP, libc::SIGQUIT] {
        // SAFETY: sigaction with a zeroed struct, an empty mask and a handler that is
        // async-signal-safe. A signal ignored on entry (`nohup`, background jobs) stays
        // ignored.
        unsafe {
            let mut old: libc::sigaction = std::mem::zeroed();
            if libc::sigaction(sig, std::ptr::null(), &mut old) != 0
                || old.sa_sigaction == libc::SIG_IGN
            {
                continue;
            }
            let mut act: libc::sigaction = std::mem::zeroed();
            act.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            act.sa_flags = libc::SA_RESTART;
            libc::sigemptyset(&mut act.sa_mask);
            libc::sigaction(sig, &act, std::ptr::null_mut());
        }
    }
}
