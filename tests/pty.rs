//! End to end: the real binary in a pseudo-terminal (pure Rust: portable-pty for the
//! terminal, vt100 to read the screen), on a copy of the default session in a temporary
//! folder. Open, jump to a bifurcation, open the help, export an SVG, add a note, save,
//! quit; reopen the saved session and find the note — asserting on the screen and the files.

use portable_pty::{CommandBuilder, PtySize, native_pty_system};
use std::io::{Read, Write};
use std::path::Path;
use std::sync::mpsc::{Receiver, channel};
use std::time::{Duration, Instant};

struct Tui {
    parser: vt100::Parser,
    rx: Receiver<Vec<u8>>,
    writer: Box<dyn Write + Send>,
    child: Box<dyn portable_pty::Child + Send + Sync>,
    master: Box<dyn portable_pty::MasterPty + Send>,
}

impl Tui {
    fn start(dir: &Path, session: &Path) -> Tui {
        let pair = native_pty_system()
            .openpty(PtySize {
                rows: 24,
                cols: 80,
                pixel_width: 0,
                pixel_height: 0,
            })
            .expect("a pseudo-terminal");
        let mut cmd = CommandBuilder::new(env!("CARGO_BIN_EXE_stickwhirl"));
        cmd.arg("--session");
        cmd.arg(session);
        cmd.cwd(dir);
        cmd.env("TERM", "xterm-256color");
        cmd.env("NO_COLOR", "1");
        let child = pair.slave.spawn_command(cmd).expect("the binary starts");
        drop(pair.slave);
        let mut reader = pair.master.try_clone_reader().unwrap();
        let writer = pair.master.take_writer().unwrap();
        let (tx, rx) = channel();
        let master = pair.master;
        std::thread::spawn(move || {
            let mut buf = [0u8; 8192];
            while let Ok(n) = reader.read(&mut buf) {
                if n == 0 || tx.send(buf[..n].to_vec()).is_err() {
                    break;
                }
            }
        });
        Tui {
            parser: vt100::Parser::new(
                std::num::NonZeroU16::new(24).unwrap(),
                std::num::NonZeroU16::new(80).unwrap(),
                0,
            ),
            rx,
            writer,
            child,
            master,
        }
    }

    /// Resize the terminal (the binary gets SIGWINCH and must redraw at the new size).
    fn resize(&mut self, rows: u16, cols: u16) {
        self.master
            .resize(PtySize {
                rows,
                cols,
                pixel_width: 0,
                pixel_height: 0,
            })
            .unwrap();
        let nz = |v| std::num::NonZeroU16::new(v).unwrap();
        self.parser.set_size(nz(rows), nz(cols));
    }

    fn screen(&self) -> String {
        self.parser.screen().contents()
    }

    /// Read output until the screen contains `text`.
    fn wait_for(&mut self, text: &str) {
        let deadline = Instant::now() + Duration::from_secs(30);
        while !self.screen().contains(text) {
            let left = deadline.saturating_duration_since(Instant::now());
            assert!(
                !left.is_zero(),
                "waiting for {text:?}; the screen:\n{}",
                self.screen()
            );
            if let Ok(bytes) = self.rx.recv_timeout(left.min(Duration::from_millis(200))) {
                self.parser.process(&bytes);
            }
        }
    }

    fn keys(&mut self, s: &str) {
        self.writer.write_all(s.as_bytes()).unwrap();
        self.writer.flush().unwrap();
    }

    fn wait_exit(&mut self) -> bool {
        let deadline = Instant::now() + Duration::from_secs(20);
        loop {
            while let Ok(bytes) = self.rx.try_recv() {
                self.parser.process(&bytes);
            }
            if let Some(status) = self.child.try_wait().unwrap() {
                return status.success();
            }
            assert!(
                Instant::now() < deadline,
                "did not exit:\n{}",
                self.screen()
            );
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

#[path = "common/own_session.rs"]
mod own_session;

/// A temporary folder with the user's own copy of the default session, `paper.yaml`
/// (the `shipped: true` marker taken out: a plain copy stays a template).
fn copy_of_the_default_session() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let session = dir.path().join("paper.yaml");
    std::fs::write(&session, own_session::own_copy_text()).unwrap();
    (dir, session)
}

/// Add a note in a notebook and wait until it is taken.
fn add_note(t: &mut Tui, text: &str) {
    t.keys("a");
    t.wait_for("note (Enter adds");
    t.keys(&format!("{text}\r"));
    t.wait_for("note added");
}

/// Files in `dir` whose names contain `part`.
fn files_with(dir: &Path, part: &str) -> Vec<std::path::PathBuf> {
    std::fs::read_dir(dir)
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.file_name().unwrap().to_string_lossy().contains(part))
        .collect()
}

#[test]
fn a_session_in_the_notebook_end_to_end() {
    let (dir, session) = copy_of_the_default_session();

    let mut t = Tui::start(dir.path(), &session);
    // Fig. 6 is not stored in the shipped session: computed in the background.
    t.wait_for("Fig. 6 computed");
    t.wait_for("point 1/");
    t.keys("n");
    t.wait_for("bifurcation");
    t.keys("?");
    t.wait_for("keys — any key closes");
    t.wait_for("next bifurcation");
    t.keys("x");
    t.keys("e");
    t.wait_for("export the current view as SVG to");
    t.wait_for("paper-fig6.svg");
    t.keys("\r");
    t.wait_for("wrote paper-fig6.svg");
    let svg = std::fs::read_to_string(dir.path().join("paper-fig6.svg")).unwrap();
    assert!(svg.contains("<svg") && svg.contains("Fig. 6"));
    t.keys("a");
    t.wait_for("note (Enter adds");
    t.keys("seen over ssh\r");
    t.wait_for("note added at");
    t.wait_for("[modified]");
    t.keys("s");
    t.wait_for("saved");
    t.keys("q");
    assert!(t.wait_exit(), "exit status 0");

    let text = std::fs::read_to_string(&session).unwrap();
    assert!(
        text.contains("seen over ssh") && text.contains("figures:"),
        "{text}"
    );
    assert!(!session::autosave_exists(&session));

    // Reopen: the figure comes from the file and the note is in the notebook.
    let mut t = Tui::start(dir.path(), &session);
    t.wait_for("point ");
    assert!(!t.screen().contains("computing"), "{}", t.screen());
    t.keys("\t");
    t.wait_for("seen over ssh");
    t.keys("\r");
    t.wait_for("(Fig. 6)");
    // The sweep figure: none stored yet, and it is not started unasked.
    t.keys("5");
    t.wait_for("No sweep is stored");
    // A bigger terminal: the layout adapts (the long key hints appear).
    t.resize(40, 140);
    t.wait_for("n/N bifurcation");
    t.keys("q");
    assert!(t.wait_exit());
}

/// A test that fails leaves no notebook running: it gets SIGHUP, as from a closed
/// terminal, and must end on it.
impl Drop for Tui {
    fn drop(&mut self) {
        if self.child.try_wait().ok().flatten().is_none() {
            let _ = self.child.kill();
        }
    }
}

/// The local modes of the pseudo-terminal, as the program left them.
fn local_modes(t: &Tui) -> libc::tcflag_t {
    let fd = t.master.as_raw_fd().expect("a unix pty");
    let mut modes: libc::termios = unsafe { std::mem::zeroed() };
    // SAFETY: tcgetattr fills the termios of an open terminal descriptor.
    assert_eq!(unsafe { libc::tcgetattr(fd, &mut modes) }, 0);
    modes.c_lflag
}

#[test]
fn sigterm_restores_the_terminal_and_keeps_the_unsaved_note() {
    signal_restores_the_terminal_and_keeps_the_unsaved_note(libc::SIGTERM);
}

/// SIGHUP (sent while the terminal is still there; a closed terminal is the watchdog's
/// case, docs/sessions.md) and SIGINT (`kill -INT`) leave as SIGTERM does.
#[test]
fn sighup_and_sigint_restore_the_terminal_and_keep_the_unsaved_note() {
    signal_restores_the_terminal_and_keeps_the_unsaved_note(libc::SIGHUP);
    signal_restores_the_terminal_and_keeps_the_unsaved_note(libc::SIGINT);
}

fn signal_restores_the_terminal_and_keeps_the_unsaved_note(signal: libc::c_int) {
    let (dir, session) = copy_of_the_default_session();
    let before = std::fs::read_to_string(&session).unwrap();
    let mut t = Tui::start(dir.path(), &session);
    t.wait_for("Fig. 6 computed");
    let raw = local_modes(&t);
    assert_eq!(
        raw & (libc::ICANON | libc::ECHO),
        0,
        "the notebook runs raw"
    );
    t.keys("a");
    t.wait_for("note (Enter adds");
    t.keys("kept through a kill\r");
    t.wait_for("[modified]");
    // At once, before the two-second autosave could have run.
    let pid = t.child.process_id().unwrap() as libc::pid_t;
    assert_eq!(unsafe { libc::kill(pid, signal) }, 0);
    assert!(!t.wait_exit(), "a signal is an error exit");
    let modes = local_modes(&t);
    assert_eq!(
        modes & (libc::ICANON | libc::ECHO | libc::ISIG),
        libc::ICANON | libc::ECHO | libc::ISIG,
        "canonical mode, echo and signals are back"
    );
    let auto = stickwhirl::session::autosave::path_for(&session);
    let kept = std::fs::read_to_string(&auto).expect("an autosave");
    assert!(kept.contains("kept through a kill"), "{kept}");
    assert_eq!(
        std::fs::read_to_string(&session).unwrap(),
        before,
        "the file is unchanged"
    );
}

mod session {
    pub fn autosave_exists(p: &std::path::Path) -> bool {
        stickwhirl::session::autosave::path_for(p).exists()
    }
}

#[test]
fn two_notebooks_on_one_file_never_lose_a_note() {
    let (dir, session) = copy_of_the_default_session();
    let mut a = Tui::start(dir.path(), &session);
    a.wait_for("Fig. 6 computed");
    let lock = stickwhirl::session::lock::path_for(&session);
    assert!(lock.exists(), "the first notebook holds the lock");
    let mut b = Tui::start(dir.path(), &session);
    b.wait_for("open in another notebook");
    b.wait_for("read-only");
    b.keys(" ");
    // Each adds a note; A saves, then B saves: B is asked, and merges.
    add_note(&mut a, "from A");
    a.keys("s");
    a.wait_for("saved");
    add_note(&mut b, "from B");
    // B's unsaved note goes to B's own autosave (two seconds after the change), never to
    // the holder's.
    let b_auto = dir.path().join(format!(
        "paper.autosave-{}.yaml",
        b.child.process_id().unwrap()
    ));
    let deadline = Instant::now() + Duration::from_secs(20);
    while !std::fs::read_to_string(&b_auto).is_ok_and(|t| t.contains("from B")) {
        assert!(Instant::now() < deadline, "no autosave of B at {b_auto:?}");
        std::thread::sleep(Duration::from_millis(100));
    }
    let holders = stickwhirl::session::autosave::path_for(&session);
    assert!(!std::fs::read_to_string(&holders).is_ok_and(|t| t.contains("from B")));
    b.keys("s");
    b.wait_for("m  merge");
    b.wait_for("is open in another notebook (pid");
    b.keys("m");
    b.wait_for("merged and saved");
    let text = std::fs::read_to_string(&session).unwrap();
    assert!(text.contains("from A") && text.contains("from B"), "{text}");
    // A goes on and saves again: the file changed on disk since A wrote it, so A is
    // asked in turn, and its merge keeps B's note.
    add_note(&mut a, "A again");
    a.keys("s");
    a.wait_for("changed by another program");
    a.keys("m");
    a.wait_for("merged and saved");
    let text = std::fs::read_to_string(&session).unwrap();
    for note in ["from A", "from B", "A again"] {
        assert!(text.contains(note), "{note} is lost:\n{text}");
    }
    // B has all three after its next save: it is still read-only, and asked again.
    b.keys("s");
    b.wait_for("m  merge");
    b.keys("m");
    b.wait_for("1 notes and 0 bookmarks of the file added");
    b.keys("q");
    assert!(b.wait_exit());
    a.keys("q");
    assert!(a.wait_exit());
    assert!(
        files_with(dir.path(), ".autosave").is_empty(),
        "every note is saved"
    );
    assert!(!lock.exists(), "the lock is released at exit");
}

/// The other notebook ended: the lock is free, so a save of the notebook that had the
/// file read-only takes it; the file changed since it was read, so it asks, and merges.
#[test]
fn after_the_other_notebook_ends_a_save_takes_the_lock_and_asks() {
    let (dir, session) = copy_of_the_default_session();
    let mut a = Tui::start(dir.path(), &session);
    a.wait_for("Fig. 6 computed");
    let mut b = Tui::start(dir.path(), &session);
    b.wait_for("read-only");
    b.keys(" ");
    add_note(&mut a, "from A");
    a.keys("s");
    a.wait_for("saved");
    a.keys("q");
    assert!(a.wait_exit());
    add_note(&mut b, "from B");
    b.keys("s");
    b.wait_for("changed by another program");
    b.keys("m");
    b.wait_for("merged and saved");
    let lock = stickwhirl::session::lock::path_for(&session);
    let holder = std::fs::read_to_string(&lock).expect("B holds the lock now");
    assert!(
        holder.starts_with(&b.child.process_id().unwrap().to_string()),
        "{holder}"
    );
    let text = std::fs::read_to_string(&session).unwrap();
    assert!(text.contains("from A") && text.contains("from B"), "{text}");
    b.keys("q");
    assert!(b.wait_exit());
    assert!(!lock.exists());
}

/// Save-as onto another existing file asks first; the lock moves to the new file.
#[test]
fn save_as_asks_before_overwriting_and_the_lock_follows() {
    let (dir, session) = copy_of_the_default_session();
    let other = dir.path().join("other.yaml");
    std::fs::write(&other, "precious: not a session\n").unwrap();
    let mut t = Tui::start(dir.path(), &session);
    t.wait_for("Fig. 6 computed");
    let old_lock = stickwhirl::session::lock::path_for(&session);
    assert!(old_lock.exists());
    t.keys("w");
    t.wait_for("save session as");
    t.keys(&"\x7f".repeat(200));
    t.keys("other.yaml\r");
    t.wait_for("exists and is not this session's file");
    t.keys("n");
    t.wait_for("left as it is");
    assert_eq!(
        std::fs::read_to_string(&other).unwrap(),
        "precious: not a session\n"
    );
    t.keys("w");
    t.wait_for("save session as");
    t.keys(&"\x7f".repeat(200));
    t.keys("new.yaml\r");
    t.wait_for("saved new.yaml");
    let new_lock = stickwhirl::session::lock::path_for(&dir.path().join("new.yaml"));
    assert!(new_lock.exists(), "the new file's lock is taken");
    assert!(!old_lock.exists(), "the old file's lock is released");
    t.keys("q");
    assert!(t.wait_exit());
    assert!(!new_lock.exists());
}

#[test]
fn a_stale_lock_is_taken_over_with_a_note() {
    let (dir, session) = copy_of_the_default_session();
    let mut gone = std::process::Command::new("true").spawn().unwrap();
    let dead = gone.id();
    gone.wait().unwrap();
    let lock = stickwhirl::session::lock::path_for(&session);
    let host = stickwhirl::session::lock::host();
    std::fs::write(&lock, format!("{dead} {host}\n")).unwrap();
    let mut t = Tui::start(dir.path(), &session);
    t.wait_for("took over the lock");
    t.keys(" ");
    t.keys("q");
    assert!(t.wait_exit());
    assert!(!lock.exists());
}
