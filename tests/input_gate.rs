//! Fuzzing the input gate: arbitrary bytes and YAML-shaped mutations of the shipped
//! sessions and of the corpus (`tests/corpus/input_gate/`, the hostile files found so far)
//! go through `session::load`. Every input is refused or loaded, quickly, and no input
//! file is ever changed. The nesting gate is checked against the parser itself: a text it
//! lets through never reaches the parser's recursion limit (128 levels, twice the gate's).

use proptest::prelude::*;
use std::path::{Path, PathBuf};
use std::time::{Duration, Instant};
use stickwhirl::session::{self, MAX_NESTING, gate};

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
    let result = session::load(&path).map_err(|e| e.to_string());
    // A hang guard, not a benchmark: these inputs take milliseconds.
    assert!(
        start.elapsed() < Duration::from_secs(1),
        "{:?}",
        start.elapsed()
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
