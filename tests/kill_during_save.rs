//! kill -9 during saves, in a loop: a child process (this test binary, re-run with an
//! environment variable) saves two different sessions over one file as fast as it can and
//! is killed with SIGKILL at a random moment. After every kill the file parses and holds
//! one of the two contents, and the next open of the folder leaves no temporary file.

use std::path::Path;
use std::process::Command;
use std::time::{Duration, Instant};
use stickwhirl::diagram::Watch;
use stickwhirl::diagram::compute_figure;
use stickwhirl::session::{self, Session};

const CHILD: &str = "STICKWHIRL_SAVE_LOOP";
const TRIALS: usize = 60;

/// The two sessions the child alternates: a big one (Fig. 6 stored, so a write takes a
/// while) and the plain paper set-up.
fn contents() -> [Session; 2] {
    let mut big = Session::leine2002();
    big.name = "big".into();
    big.figures.insert(
        6,
        compute_figure(6, &big.params, 6.0, &Watch::default()).unwrap(),
    );
    [big, Session::leine2002()]
}

/// The child's side: save forever (until killed).
#[test]
#[ignore = "run by kill_9_during_saves as its child"]
fn save_loop_child() {
    let Ok(path) = std::env::var(CHILD) else {
        return;
    };
    let sessions = contents();
    for i in 0.. {
        session::save(&sessions[i % 2], Path::new(&path)).unwrap();
    }
}

#[test]
fn kill_9_during_saves_never_leaves_a_partial_file_or_a_temporary() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("s.yaml");
    let expected = contents().map(|s| s.to_yaml().unwrap());
    // A simple generator is enough to spread the kills over the write-and-rename cycle.
    let mut seed = 0x2545_f491_4f6c_dd1du64;
    let mut removed = 0;
    for trial in 0..TRIALS {
        let _ = std::fs::remove_file(&path);
        let mut child = Command::new(std::env::current_exe().unwrap())
            .args(["save_loop_child", "--exact", "--ignored", "--quiet"])
            .env(CHILD, &path)
            .stdout(std::process::Stdio::null())
            .spawn()
            .unwrap();
        let deadline = Instant::now() + Duration::from_secs(30);
        while !path.exists() {
            assert!(Instant::now() < deadline, "the child never saved");
            std::thread::sleep(Duration::from_millis(1));
        }
        seed ^= seed << 13;
        seed ^= seed >> 7;
        seed ^= seed << 17;
        std::thread::sleep(Duration::from_micros(seed % 20_000));
        child.kill().unwrap();
        child.wait().unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            expected.contains(&text),
            "trial {trial}: the file is neither the old nor the new content"
        );
        let temporaries = |d: &Path| {
            std::fs::read_dir(d)
                .unwrap()
                .filter(|e| {
                    let e = e.as_ref().unwrap();
                    e.file_name().to_string_lossy().contains(".tmp-")
                })
                .count()
        };
        removed += temporaries(dir.path());
        // The next open removes what the killed save left.
        session::load(&path).unwrap();
        assert_eq!(temporaries(dir.path()), 0, "trial {trial}");
    }
    eprintln!("{TRIALS} kills, {removed} left a temporary file that the next open removed");
}
