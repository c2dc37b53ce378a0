//! Fuzzing the input gate: arbitrary bytes and YAML-shaped mutations of the shipped
//! sessions and of the corpus (`tests/corpus/input_gate/`, the hostile files found so far)
//! go through `session::load`. Every input is refused or loaded, quickly, and no input
//! file is ever changed. The nesting gate is checked against the parser itself: a text it
//! lets through never reaches the parser's recursion limit (128 levels, twice the gate's).

use proptest::prelude::*;
use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use stickwhirl::session::{self, MAX_NESTING, gate};

/// Heap bytes in use by this thread and their peak, counted by a global allocator wrapper
/// (per thread: the harness runs the other tests on other threads meanwhile). A load runs
/// on the calling thread only, so its peak is the load's.
struct Counting;
thread_local! {
    static IN_USE: Cell<usize> = const { Cell::new(0) };
    static PEAK: Cell<usize> = const { Cell::new(0) };
}

unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        // `try_with`: the allocator also runs while a thread's locals are torn down.
        let _ = IN_USE.try_with(|c| {
            let now = c.get() + layout.size();
            c.set(now);
            let _ = PEAK.try_with(|p| p.set(p.get().max(now)));
        });
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // Memory freed here that another thread allocated only lowers this count early.
        let _ = IN_USE.try_with(|c| c.set(c.get().saturating_sub(layout.size())));
        unsafe { System.dealloc(ptr, layout) }
    }
}

#[global_allocator]
static GLOBAL: Counting = Counting;

/// The most heap a load may take above what the thread held before it (issue 12: "within
/// 1 s and 100 MB").
const MEMORY_BOUND: usize = 100 * 1000 * 1000;

/// `f`'s result and the peak heap it took above what was in use when it started.
fn peak_during<T>(f: impl FnOnce() -> T) -> (T, usize) {
    let base = IN_USE.with(Cell::get);
    PEAK.with(|p| p.set(base));
    let out = f();
    (out, PEAK.with(Cell::get) - base)
}

fn corpus_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("tests/corpus/input_gate")
}

/// The seeds: the shipped sessions and the corpus.
fn seeds() -> Vec<String> {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files: Vec<PathBuf> = ["sessions/leine2002.yaml", "sessions/stable-e3.yaml"]
        .iter()
        .map(|f| root.join(f))
        .collect();
    let mut corpus: Vec<PathBuf> = std::fs::read_dir(corpus_dir())
        .unwrap()
        .map(|e| e.unwrap().path())
        .collect();
    corpus.sort();
    files.extend(corpus);
    files
        .iter()
        .map(|f| std::fs::read_to_string(f).unwrap())
        .collect()
}

/// Load `bytes` from a file: refused or loaded within the hang guard, the file unchanged.
fn through_the_gate(bytes: &[u8]) -> Result<session::Session, String> {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("fuzz.yaml");
    std::fs::write(&path, bytes).unwrap();
    let start = Instant::now();
    let (result, peak) = peak_during(|| session::load(&path).map_err(|e| e.to_string()));
    // A hang guard, not a benchmark: these inputs take milliseconds.
    assert!(
        start.elapsed() < Duration::from_secs(1),
        "{:?}",
        start.elapsed()
    );
    assert!(
        peak < MEMORY_BOUND,
        "the load took {peak} bytes of heap at its peak"
    );
    assert_eq!(
        std::fs::read(&path).unwrap(),
        bytes,
        "the input file is unchanged"
    );
    if let Err(e) = &result {
        assert!(e.contains("fuzz.yaml"), "the error names the file: {e}");
    }
    result
}

/// YAML's indicators and the shapes of past bypasses, to splice into a seed.
const PIECES: [&str; 24] = [
    "[", "]", "{", "}", ",", "'", "\"", "#", ": ", "- ", "? ", "\n", "  ", "it's", "&a ", "*a",
    "!!str ", "|\n", ">-\n", ".nan", "1e308", "-1", "\\", "\t",
];

#[derive(Clone, Debug)]
enum Mutation {
    Insert(usize, String),
    Delete(usize, usize),
    DuplicateLine(usize),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let piece = prop_oneof![
        proptest::sample::select(PIECES.to_vec()).prop_map(str::to_string),
        // A run deep enough to reach the parser's recursion limit if it were let through.
        (
            proptest::sample::select(vec!["[", "{", "- ", "? ", "[a: "]),
            130usize..300
        )
            .prop_map(|(p, n)| p.repeat(n)),
        "[ -~]{0,12}",
    ];
    prop_oneof![
        (any::<usize>(), piece).prop_map(|(at, s)| Mutation::Insert(at, s)),
        (any::<usize>(), 0usize..40).prop_map(|(at, n)| Mutation::Delete(at, n)),
        any::<usize>().prop_map(Mutation::DuplicateLine),
    ]
}

fn apply(text: &str, m: &Mutation) -> String {
    let bytes = text.as_bytes();
    let at = |i: usize| {
        if bytes.is_empty() {
            0
        } else {
            i % (bytes.len() + 1)
        }
    };
    let mut out = bytes.to_vec();
    match m {
        Mutation::Insert(i, s) => {
            out.splice(at(*i)..at(*i), s.bytes());
        }
        Mutation::Delete(i, n) => {
            let a = at(*i);
            out.drain(a..(a + n).min(out.len()));
        }
        Mutation::DuplicateLine(i) => {
            let lines: Vec<&str> = text.lines().collect();
            if !lines.is_empty() {
                let l = lines[i % lines.len()];
                out.splice(0..0, format!("{l}\n").into_bytes());
            }
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// A text the gate lets through never nests past the parser's recursion limit.
fn gate_is_sound(text: &str) -> Result<(), TestCaseError> {
    if gate::check_nesting(text, MAX_NESTING).is_ok()
        && let Err(e) = yaml_serde::from_str::<yaml_serde::Value>(text)
    {
        prop_assert!(
            !e.to_string().contains("recursion limit"),
            "the gate let through nesting the parser refused: {e}\n{text}"
        );
    }
    Ok(())
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, failure_persistence: None, ..ProptestConfig::default() })]

    #[test]
    fn arbitrary_bytes_are_refused_or_loaded(bytes in proptest::collection::vec(any::<u8>(), 0..2000)) {
        let _ = through_the_gate(&bytes);
    }

    #[test]
    fn mutated_sessions_are_refused_or_loaded(
        seed in any::<prop::sample::Index>(),
        muts in proptest::collection::vec(mutation(), 1..6),
    ) {
        let seeds = seeds();
        let mut text = seed.get(&seeds).clone();
        for m in &muts {
            text = apply(&text, m);
        }
        gate_is_sound(&text)?;
        if let Ok(s) = through_the_gate(text.as_bytes()) {
            // What loads is valid: it saves and loads back the same.
            let back = session::parse(&s.to_yaml().unwrap(), Path::new("back.yaml")).unwrap();
            prop_assert_eq!(back, s);
        }
    }
}

/// Every file of the corpus is refused or loaded as its name says.
#[test]
fn the_corpus_is_refused_or_loaded_as_named() {
    let mut n = 0;
    for entry in std::fs::read_dir(corpus_dir()).unwrap() {
        let path = entry.unwrap().path();
        let name = path.file_name().unwrap().to_string_lossy().into_owned();
        let bytes = std::fs::read(&path).unwrap();
        let result = through_the_gate(&bytes);
        match name.split('-').next() {
            Some("refuse") => assert!(result.is_err(), "{name} loaded"),
            Some("load") => assert!(result.is_ok(), "{name}: {result:?}"),
            _ => panic!("{name}: corpus files are named refuse-* or load-*"),
        }
        n += 1;
    }
    assert!(n >= 10, "the corpus has {n} files");
}

/// Big inputs, each at a limit of the gate: the memory of a load is bounded by the token
/// cap (the parser holds every event of a document at once), the file's size by the byte
/// cap. Each is refused or loaded within 1 s of CPU and 100 MB; the measured peaks are
/// printed (`--nocapture`) and quoted in docs/sessions.md.
#[test]
fn inputs_at_the_caps_stay_within_the_memory_bound() {
    let header = "schema_version: 2\nname: big\n";
    let tokens_per_value = 2; // a flow entry: the value and its comma
    let values = session::MAX_TOKENS / tokens_per_value;
    let mut dense = String::from(header);
    dense.push_str("description: [");
    dense.push_str(&"0,".repeat(values - 20));
    dense.push_str("0]\n");
    let just_over = {
        let mut t = String::from(header);
        t.push_str("description: [");
        t.push_str(&"0,".repeat(values + 10));
        t.push_str("0]\n");
        t
    };
    let cap = session::MAX_FILE_BYTES as usize;
    let mut long_comment = String::from("# ");
    long_comment.push_str(&"x".repeat(cap - 4096));
    long_comment.push('\n');
    long_comment.push_str(
        &std::fs::read_to_string(
            Path::new(env!("CARGO_MANIFEST_DIR")).join("sessions/leine2002.yaml"),
        )
        .unwrap(),
    );
    let long_string = format!("{header}description: \"{}\"\n", "y".repeat(cap - 100));
    for (name, text) in [
        ("dense values just under the token cap", &dense),
        ("dense values just over the token cap", &just_over),
        ("a comment of the byte cap", &long_comment),
        ("a string of the byte cap", &long_string),
    ] {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("big.yaml");
        std::fs::write(&path, text).unwrap();
        let cpu = cpu_seconds();
        let (result, peak) = peak_during(|| session::load(&path).map_err(|e| e.to_string()));
        let cpu = cpu_seconds() - cpu;
        println!(
            "{name}: {} bytes, {}, peak heap {:.1} MB, {cpu:.2} s CPU",
            text.len(),
            match &result {
                Ok(_) => "loaded".to_string(),
                Err(e) => format!("refused ({})", e.chars().take(90).collect::<String>()),
            },
            peak as f64 / 1e6
        );
        assert!(peak < MEMORY_BOUND, "{name}: {peak} bytes");
        // CPU time, not wall time: the machine may be loaded by other work.
        assert!(cpu < 1.0, "{name}: {cpu} s CPU");
    }
}

/// CPU time of this process so far [s].
fn cpu_seconds() -> f64 {
    let mut u: libc::rusage = unsafe { std::mem::zeroed() };
    // SAFETY: getrusage fills the struct it is given.
    unsafe { libc::getrusage(libc::RUSAGE_THREAD, &mut u) };
    u.ru_utime.tv_sec as f64
        + u.ru_utime.tv_usec as f64 * 1e-6
        + u.ru_stime.tv_sec as f64
        + u.ru_stime.tv_usec as f64 * 1e-6
}
