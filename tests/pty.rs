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

/// A temporary folder with a copy of the default session, `paper.yaml`.
fn copy_of_the_default_session() -> (tempfile::TempDir, std::path::PathBuf) {
    let dir = tempfile::tempdir().unwrap();
    let session = dir.path().join("paper.yaml");
    std::fs::copy(
        Path::new(env!("CARGO_MANIFEST_DIR")).join("sessions/leine2002.yaml"),
        &session,
    )
    .unwrap();
    (dir, session)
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
    assert_eq!(unsafe { libc::kill(pid, libc::SIGTERM) }, 0);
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
    // Each adds a note; A saves, then B tries to.
    a.keys("a");
    a.wait_for("note (Enter adds");
    a.keys("from A\r");
    a.wait_for("[modified]");
    a.keys("s");
    a.wait_for("saved");
    b.keys("a");
    b.wait_for("note (Enter adds");
    b.keys("from B\r");
    b.wait_for("[modified]");
    b.keys("s");
    b.wait_for("has this file open; w saves a copy");
    b.keys("q");
    b.wait_for("quit without saving (they stay in the autosave)");
    b.keys("y");
    assert!(b.wait_exit());
    a.keys("q");
    assert!(a.wait_exit());
    let text = std::fs::read_to_string(&session).unwrap();
    assert!(
        text.contains("from A") && !text.contains("from B"),
        "{text}"
    );
    // B's note is in B's own autosave; A's is not overwritten by it.
    let b_auto = std::fs::read_dir(dir.path())
        .unwrap()
        .map(|e| e.unwrap().path())
        .find(|p| p.to_string_lossy().contains(".autosave-"))
        .expect("the read-only notebook's own autosave");
    assert!(std::fs::read_to_string(&b_auto).unwrap().contains("from B"));
    assert!(
        !session::autosave_exists(&session),
        "A saved: no autosave of A"
    );
    assert!(!lock.exists(), "the lock is released at exit");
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
