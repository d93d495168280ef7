//! Output safety: targets that are not regular files, outputs that are inputs or each other,
//! all-or-nothing writes, temporaries removed on SIGINT/SIGTERM and after a killed run, and
//! long file names. Every refusal must leave what was on disk byte for byte.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

const OLD: &[u8] = b"the previous, complete file: must survive a refused or failed run\n";

/// A copy of the baseline glider in `dir`, so that overwriting it would show.
fn glider_in(dir: &Path) -> (PathBuf, Vec<u8>) {
    let bytes = std::fs::read(common::repo().join("scenarios/baseline.json")).unwrap();
    let path = dir.join("g.json");
    std::fs::write(&path, &bytes).unwrap();
    (path, bytes)
}

fn glidersim(dir: &Path, args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_glidersim"))
        .current_dir(dir)
        .args(args)
        .output()
        .unwrap()
}

/// The run failed, and its message says "cannot write" and every one of `needles`.
fn assert_refused(out: &Output, needles: &[&str]) {
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(!out.status.success(), "the run succeeded: {err}");
    assert!(err.contains("cannot write"), "{err}");
    assert!(!err.contains("cannot read"), "{err}");
    for n in needles {
        assert!(err.contains(n), "`{n}` missing from: {err}");
    }
}

fn names(dir: &Path) -> Vec<String> {
    let mut v: Vec<String> = std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().file_name().to_string_lossy().into_owned())
        .collect();
    v.sort();
    v
}

/// The documented temporary of process `pid`: `.glidersim-<hash>-<pid>.part` in `dir`.
fn temporary_of(dir: &Path, pid: u32) -> Option<PathBuf> {
    let suffix = format!("-{pid}.part");
    names(dir)
        .into_iter()
        .find(|n| n.starts_with(".glidersim-") && n.ends_with(&suffix))
        .map(|n| dir.join(n))
}

#[test]
fn a_device_node_is_refused_and_left_as_it_is() {
    use std::os::unix::fs::FileTypeExt;
    let dir = common::temp_dir("device");
    let (g, _) = glider_in(&dir);
    let node = dir.join("null");
    // The /dev/null device (char 1:3) as root; a FIFO, also not a regular file, otherwise.
    let made = Command::new("mknod")
        .arg(&node)
        .args(["c", "1", "3"])
        .status()
        .is_ok_and(|s| s.success())
        || Command::new("mkfifo")
            .arg(&node)
            .status()
            .is_ok_and(|s| s.success());
    if !made {
        eprintln!("note: neither mknod nor mkfifo works here; device-node case skipped");
        return;
    }
    let kind = std::fs::symlink_metadata(&node).unwrap().file_type();
    let out = glidersim(&dir, &["fly", g.to_str().unwrap(), "--mcap", "null"]);
    assert_refused(&out, &["--mcap", "null", "not a regular file"]);
    let after = std::fs::symlink_metadata(&node).unwrap().file_type();
    assert!(after.is_char_device() || after.is_fifo(), "{after:?}");
    assert_eq!(after.is_char_device(), kind.is_char_device());
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_directory_target_fails_before_flying_and_the_other_output_is_kept() {
    let dir = common::temp_dir("directory");
    let (g, _) = glider_in(&dir);
    std::fs::write(dir.join("a.mcap"), OLD).unwrap();
    std::fs::create_dir(dir.join("b.rrd")).unwrap();
    let out = glidersim(
        &dir,
        &[
            "fly",
            g.to_str().unwrap(),
            "--mcap",
            "a.mcap",
            "--rrd",
            "b.rrd",
        ],
    );
    assert_refused(&out, &["--rrd", "b.rrd", "is a directory"]);
    assert_eq!(std::fs::read(dir.join("a.mcap")).unwrap(), OLD);
    assert!(dir.join("b.rrd").is_dir());
    assert_eq!(std::fs::read_dir(dir.join("b.rrd")).unwrap().count(), 0);
    assert_eq!(names(&dir), ["a.mcap", "b.rrd", "g.json"]);

    // The same for a single-file command.
    let out = glidersim(&dir, &["man", "--output", "b.rrd"]);
    assert_refused(&out, &["--output", "b.rrd", "is a directory"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_symbolic_link_is_refused_and_neither_it_nor_its_target_changes() {
    let dir = common::temp_dir("symlink");
    let (g, _) = glider_in(&dir);
    std::fs::write(dir.join("real.mcap"), OLD).unwrap();
    std::os::unix::fs::symlink("real.mcap", dir.join("link.mcap")).unwrap();
    let out = glidersim(&dir, &["fly", g.to_str().unwrap(), "--mcap", "link.mcap"]);
    assert_refused(&out, &["--mcap", "link.mcap", "symbolic link"]);
    assert_eq!(
        std::fs::read_link(dir.join("link.mcap")).unwrap(),
        Path::new("real.mcap")
    );
    assert_eq!(std::fs::read(dir.join("real.mcap")).unwrap(), OLD);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn an_output_that_is_an_input_is_refused_in_every_command() {
    let dir = common::temp_dir("input");
    let (_, glider) = glider_in(&dir);
    std::fs::create_dir(dir.join("sub")).unwrap();
    let design = std::fs::read(common::repo().join("scenarios/baseline-design.json")).unwrap();
    std::fs::write(dir.join("d.json"), &design).unwrap();
    // polar writes polar_<quantity>.svg into its folder: an input of that name is in the way.
    std::fs::create_dir(dir.join("plots")).unwrap();
    std::fs::write(dir.join("plots/polar_cl.svg"), &glider).unwrap();
    let cases: &[(&[&str], &str, &str)] = &[
        // Different spellings of g.json: ./, an absolute path, through a folder and back.
        (&["fly", "g.json", "--mcap", "./g.json"], "--mcap", "g.json"),
        (
            &["fly", "g.json", "--rrd", "sub/../g.json"],
            "--rrd",
            "g.json",
        ),
        (&["sweep", "g.json", "--plot", "g.json"], "--plot", "g.json"),
        (
            &["modes", "g.json", "--plot", "./g.json"],
            "--plot",
            "g.json",
        ),
        (
            &["montecarlo", "g.json", "-n", "2", "--hist", "g.json"],
            "--hist",
            "g.json",
        ),
        (
            &["design", "d.json", "-o", "./d.json"],
            "--output",
            "d.json",
        ),
        (
            &["polar", "plots/polar_cl.svg", "--plot-dir", "plots"],
            "--plot-dir",
            "polar_cl.svg",
        ),
    ];
    let abs = dir.join("g.json");
    let abs_case: &[&str] = &["fly", "g.json", "--mcap", abs.to_str().unwrap()];
    for (args, flag, file) in cases
        .iter()
        .copied()
        .chain([(abs_case, "--mcap", "g.json")])
    {
        let out = glidersim(&dir, args);
        assert_refused(&out, &[flag, file, "is the input file"]);
        assert_eq!(
            std::fs::read(dir.join("g.json")).unwrap(),
            glider,
            "{args:?}"
        );
        assert_eq!(
            std::fs::read(dir.join("d.json")).unwrap(),
            design,
            "{args:?}"
        );
        assert_eq!(
            std::fs::read(dir.join("plots/polar_cl.svg")).unwrap(),
            glider,
            "{args:?}"
        );
    }
    // Nothing else was written by any of the refused runs.
    assert_eq!(names(&dir), ["d.json", "g.json", "plots", "sub"]);
    assert_eq!(names(&dir.join("plots")), ["polar_cl.svg"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn two_outputs_on_one_file_are_refused() {
    let dir = common::temp_dir("twice");
    let (g, _) = glider_in(&dir);
    std::fs::write(dir.join("x"), OLD).unwrap();
    let out = glidersim(
        &dir,
        &["fly", g.to_str().unwrap(), "--mcap", "x", "--rrd", "./x"],
    );
    assert_refused(&out, &["--rrd", "./x", "same file as the output x"]);
    assert!(!String::from_utf8_lossy(&out.stdout).contains("written"));
    assert_eq!(std::fs::read(dir.join("x")).unwrap(), OLD);
    assert_eq!(names(&dir), ["g.json", "x"]);
    // design's two outputs, checked against each other before the steps run.
    let design = common::repo().join("scenarios/baseline-design.json");
    let d = design.to_str().unwrap();
    let out = glidersim(
        &dir,
        &["design", d, "--steps", "-o", "x", "--design-output", "x"],
    );
    assert_refused(&out, &["--design-output", "same file as the output x"]);
    assert_eq!(std::fs::read(dir.join("x")).unwrap(), OLD);
    // optimize's four, likewise.
    let out = glidersim(
        &dir,
        &[
            "optimize",
            d,
            "-p",
            "4",
            "-g",
            "0",
            "-o",
            "x",
            "--history",
            "./x",
        ],
    );
    assert_refused(&out, &["--history", "same file as the output x"]);
    assert_eq!(names(&dir), ["g.json", "x"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn crosscheck_writes_every_plot_or_none() {
    let dir = common::temp_dir("crosscheck");
    let (g, _) = glider_in(&dir);
    // A first run names the plots; then one of them becomes a folder.
    let out = glidersim(
        &dir,
        &["crosscheck", g.to_str().unwrap(), "--plot-dir", "cc"],
    );
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let plots = names(&dir.join("cc"));
    assert!(plots.len() >= 2, "{plots:?}");
    for p in &plots {
        std::fs::write(dir.join("cc").join(p), OLD).unwrap();
    }
    let blocked = &plots[plots.len() - 1];
    std::fs::remove_file(dir.join("cc").join(blocked)).unwrap();
    std::fs::create_dir(dir.join("cc").join(blocked)).unwrap();
    let out = glidersim(
        &dir,
        &["crosscheck", g.to_str().unwrap(), "--plot-dir", "cc"],
    );
    assert_refused(&out, &["--plot-dir", blocked, "is a directory"]);
    for p in &plots[..plots.len() - 1] {
        assert_eq!(std::fs::read(dir.join("cc").join(p)).unwrap(), OLD, "{p}");
    }
    assert_eq!(names(&dir.join("cc")), plots);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_failed_write_in_a_batch_leaves_every_previous_file() {
    let dir = common::temp_dir("batch");
    let (a, b) = (dir.join("a.svg"), dir.join("b.svg"));
    std::fs::write(&a, OLD).unwrap();
    let mut batch = glidersim::io::OutputBatch::new();
    batch.write_bytes(&a, b"new a").unwrap();
    let e = batch.write(&b, |tmp| {
        std::fs::write(tmp, b"half of b").unwrap();
        Err(glidersim::Error::Invalid("disk full".into()))
    });
    assert!(e.is_err());
    drop(batch);
    assert_eq!(std::fs::read(&a).unwrap(), OLD);
    assert_eq!(names(&dir), ["a.svg"]);
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_failed_rename_undoes_the_renames_already_done() {
    let dir = common::temp_dir("rollback");
    let (a, b, c) = (dir.join("a.svg"), dir.join("b.svg"), dir.join("c.svg"));
    std::fs::write(&a, OLD).unwrap();
    let mut batch = glidersim::io::OutputBatch::new();
    batch.write_bytes(&a, b"new a").unwrap();
    batch.write_bytes(&b, b"new b").unwrap();
    batch.write_bytes(&c, b"new c").unwrap();
    // c's temporary vanishes before the commit: its rename fails after a's and b's.
    let tmp_c = glidersim::io::temp_path(&c, std::process::id());
    assert!(tmp_c.exists(), "c's temporary exists before the commit");
    std::fs::remove_file(&tmp_c).unwrap();
    let e = batch.commit().unwrap_err().to_string();
    assert!(e.contains("c.svg") && e.contains("cannot write"), "{e}");
    // a is back to its previous bytes, b (new) is gone again, nothing else is left.
    assert_eq!(std::fs::read(&a).unwrap(), OLD);
    assert_eq!(names(&dir), ["a.svg"]);
    std::fs::remove_dir_all(&dir).ok();
}

/// Start a long logging flight, wait until its temporary holds data, send `signal`.
fn interrupt_a_write(tag: &str, signal: &str, code: i32, previous: Option<&[u8]>) {
    let dir = common::temp_dir(tag);
    glider_in(&dir);
    let path = dir.join("big.mcap");
    if let Some(bytes) = previous {
        std::fs::write(&path, bytes).unwrap();
    }
    // A 6 ft-lbf flight lasts about 83 s: at 1 kHz the MCAP and the rerun log take seconds
    // to write.
    let mut command = Command::new(env!("CARGO_BIN_EXE_glidersim"));
    // The child starts with the default dispositions: glidersim keeps a signal that was ignored
    // when it started (`nohup`, a background job of a script ignores HUP, INT and QUIT), and
    // this test may itself run under one.
    // SAFETY: only async-signal-safe calls between fork and exec.
    unsafe {
        use std::os::unix::process::CommandExt;
        command.pre_exec(|| {
            for s in [libc::SIGHUP, libc::SIGINT, libc::SIGQUIT, libc::SIGTERM] {
                libc::signal(s, libc::SIG_DFL);
            }
            Ok(())
        });
    }
    let mut child = command
        .current_dir(&dir)
        .args(["fly", "g.json", "--energy", "6", "--log-rate", "1000"])
        .args(["--mcap", "big.mcap", "--rrd", "big.rrd"])
        .stdout(std::process::Stdio::null())
        .spawn()
        .unwrap();
    let pid = child.id();
    let started = std::time::Instant::now();
    let tmp = loop {
        let t = temporary_of(&dir, pid);
        if let Some(t) = t.filter(|t| std::fs::metadata(t).is_ok_and(|m| m.len() > 0)) {
            break t;
        }
        assert!(
            child.try_wait().unwrap().is_none(),
            "the run ended before it wrote"
        );
        assert!(started.elapsed().as_secs() < 120, "no temporary appeared");
        std::thread::sleep(std::time::Duration::from_millis(1));
    };
    let number = match signal {
        "-TERM" => libc::SIGTERM,
        "-INT" => libc::SIGINT,
        "-HUP" => libc::SIGHUP,
        "-QUIT" => libc::SIGQUIT,
        other => panic!("no signal {other}"),
    };
    // Directly, not by spawning kill(1): the window is the length of the write.
    // SAFETY: kill(2) on our own child's pid.
    assert_eq!(unsafe { libc::kill(pid as libc::pid_t, number) }, 0);
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(code), "{status:?}");
    assert!(!tmp.exists(), "{} left behind", tmp.display());
    match previous {
        Some(bytes) => assert_eq!(std::fs::read(&path).unwrap(), bytes),
        None => assert!(!path.exists(), "an interrupted run left {}", path.display()),
    }
    assert_eq!(names(&dir).len(), 1 + usize::from(previous.is_some()));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn sigterm_mid_write_removes_the_temporary_and_exits_143() {
    interrupt_a_write("sigterm", "-TERM", 143, None);
}

#[test]
fn sigint_mid_write_removes_the_temporary_and_keeps_the_previous_file() {
    interrupt_a_write("sigint", "-INT", 130, Some(OLD));
}

#[test]
fn sighup_and_sigquit_mid_write_remove_the_temporaries() {
    interrupt_a_write("sighup", "-HUP", 129, Some(OLD));
    interrupt_a_write("sigquit", "-QUIT", 131, None);
}

#[test]
fn stale_temporaries_of_a_target_are_removed_on_its_next_write() {
    let dir = common::temp_dir("stale");
    // A pid that has just exited (and been reaped) is not running.
    let mut done = Command::new("true").spawn().unwrap();
    let dead = done.id();
    done.wait().unwrap();
    let target = dir.join("page.1");
    let stale = glidersim::io::temp_path(&target, dead);
    let live = glidersim::io::temp_path(&target, std::process::id());
    let other = glidersim::io::temp_path(&dir.join("other.1"), dead);
    for t in [&stale, &live, &other] {
        std::fs::write(t, b"half a file").unwrap();
    }
    let out = glidersim(&dir, &["man", "--output", "page.1"]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    assert!(!stale.exists(), "the dead run's temporary is still there");
    // A running process's temporary and another target's are not this write's to remove.
    assert!(live.exists() && other.exists());
    let page = std::fs::read_to_string(&target).unwrap();
    assert!(page.contains("glidersim"), "{page}");
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_250_character_file_name_is_written() {
    let dir = common::temp_dir("long");
    let (g, _) = glider_in(&dir);
    let name = format!("{}.mcap", "n".repeat(245));
    assert_eq!(name.len(), 250);
    let out = glidersim(&dir, &["fly", g.to_str().unwrap(), "--mcap", &name]);
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let bytes = std::fs::read(dir.join(&name)).unwrap();
    // MCAP files begin with the magic bytes 0x89 "MCAP0" \r \n.
    assert_eq!(&bytes[..8], b"\x89MCAP0\r\n");
    assert_eq!(names(&dir), ["g.json".to_string(), name.clone()]);
    // The temporary name stays short whatever the target's length.
    let tmp = glidersim::io::temp_path(&dir.join(&name), u32::MAX);
    assert!(tmp.file_name().unwrap().len() <= 43, "{}", tmp.display());
    std::fs::remove_dir_all(&dir).ok();
}

/// Files glidersim names in an output folder replace only files it wrote there (recorded
/// in the folder's `.glidersim-outputs`): a user's `theta.svg` or `logs/g.mcap` is refused
/// by name before any flight, ours are replaced, ours edited since are refused again.
#[test]
fn folder_outputs_replace_only_our_own_files() {
    let dir = common::temp_dir("owned");
    glider_in(&dir);
    let figures = dir.join("figs");
    std::fs::create_dir_all(&figures).unwrap();
    std::fs::write(figures.join("theta.svg"), OLD).unwrap();
    let fly_plot = [
        "fly",
        "g.json",
        "-e",
        "8",
        "--no-ground-effect",
        "--plot",
        "figs",
    ];
    let out = glidersim(&dir, &fly_plot);
    assert_refused(&out, &["--plot", "theta.svg", "not written by glidersim"]);
    assert_eq!(std::fs::read(figures.join("theta.svg")).unwrap(), OLD);
    assert_eq!(
        names(&figures),
        ["theta.svg"],
        "a refused run wrote figures"
    );
    // Without the user's file the run writes, and a second run replaces its own figures.
    std::fs::remove_file(figures.join("theta.svg")).unwrap();
    for _ in 0..2 {
        let out = glidersim(&dir, &fly_plot);
        assert!(
            out.status.success(),
            "{}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    assert_eq!(names(&figures).len(), 7, "{:?}", names(&figures));
    // One of ours edited since: refused, as a user's file is.
    let mut edited = std::fs::read(figures.join("alpha.svg")).unwrap();
    edited.extend_from_slice(b"<!-- my note -->");
    std::fs::write(figures.join("alpha.svg"), &edited).unwrap();
    let out = glidersim(&dir, &fly_plot);
    assert_refused(&out, &["--plot", "alpha.svg", "changed since"]);
    assert_eq!(std::fs::read(figures.join("alpha.svg")).unwrap(), edited);
    // The logs folder follows the same rule.
    std::fs::create_dir_all(dir.join("logs")).unwrap();
    std::fs::write(dir.join("logs/g.mcap"), OLD).unwrap();
    let out = glidersim(
        &dir,
        &["fly", "g.json", "-e", "8", "--no-ground-effect", "--log"],
    );
    assert_refused(&out, &["--log", "g.mcap"]);
    assert_eq!(std::fs::read(dir.join("logs/g.mcap")).unwrap(), OLD);
    std::fs::remove_dir_all(&dir).ok();
}

/// A full disk is said as such, naming the file, and leaves nothing behind: a 64 KiB tmpfs
/// (mounting needs root, as here and in CI; elsewhere the test says it did not run).
#[test]
fn a_full_disk_is_reported_by_file_and_leaves_nothing() {
    let dir = common::temp_dir("enospc");
    glider_in(&dir);
    let mnt = dir.join("tiny");
    std::fs::create_dir_all(&mnt).unwrap();
    let mounted = Command::new("mount")
        .args(["-t", "tmpfs", "-o", "size=64k", "tmpfs"])
        .arg(&mnt)
        .status()
        .is_ok_and(|s| s.success());
    if !mounted {
        eprintln!("a_full_disk_is_reported_by_file_and_leaves_nothing: cannot mount a tmpfs here; not run");
        return;
    }
    let out = glidersim(
        &dir,
        &[
            "fly",
            "g.json",
            "-e",
            "8",
            "--no-ground-effect",
            "--log-rate",
            "1000",
            "--csv",
            "tiny/t.csv",
        ],
    );
    let listed = names(&mnt);
    let _ = Command::new("umount").arg(&mnt).status();
    assert_refused(&out, &["cannot write tiny/t.csv: no space left on device"]);
    assert!(listed.is_empty(), "left on the full disk: {listed:?}");
    std::fs::remove_dir_all(&dir).ok();
}
