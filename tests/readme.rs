//! README is a user's guide: every command line it shows must be one the CLI has. Each
//! `stickwhirl …` line of its code blocks (also as `cargo run --release -- …`) is parsed
//! into its command and flags, and `stickwhirl COMMAND --help` must list every flag.

use std::process::Command;

fn readme() -> String {
    std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/README.md")).unwrap()
}

/// The lines of README's shell code blocks (```sh), continuation lines (`\`) joined;
/// blocks of output and screens (```text) are not commands.
fn code_lines(text: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut inside = false;
    let mut shell = false;
    let mut pending = String::new();
    for line in text.lines() {
        if let Some(lang) = line.trim_start().strip_prefix("```") {
            if !inside {
                shell = matches!(lang.trim(), "sh" | "bash" | "console" | "shell");
            }
            inside = !inside;
            continue;
        }
        if !inside || !shell {
            continue;
        }
        let l = line.trim();
        if let Some(head) = l.strip_suffix('\\') {
            pending.push_str(head);
            pending.push(' ');
            continue;
        }
        pending.push_str(l);
        out.push(std::mem::take(&mut pending));
    }
    out
}

/// The words after the program name of a stickwhirl command line, if it is one.
fn stickwhirl_words(line: &str) -> Option<Vec<String>> {
    let line = line.trim_start_matches("$ ");
    let rest = line
        .strip_prefix("cargo run --release -- ")
        .or_else(|| line.strip_prefix("stickwhirl "))?;
    // A comment ends the command.
    let rest = rest.split(" #").next().unwrap_or(rest);
    Some(rest.split_whitespace().map(str::to_string).collect())
}

/// The command and the flags of a command line (`[--flag X]` and `--flag=X` included).
fn command_and_flags(words: &[String]) -> (Option<String>, Vec<String>) {
    let mut command = None;
    let mut flags = Vec::new();
    let mut skip_value = false;
    for w in words {
        let w = w.trim_matches(|c| c == '[' || c == ']');
        if let Some(flag) = w.strip_prefix("--") {
            let name = flag.split('=').next().unwrap_or(flag);
            flags.push(format!("--{name}"));
            // `--session FILE` is global and comes before the command.
            skip_value = name == "session";
        } else if skip_value {
            skip_value = false;
        } else if command.is_none()
            && !w.is_empty()
            && w.chars().all(|c| c.is_ascii_lowercase() || c == '-')
        {
            command = Some(w.to_string());
        }
    }
    (command, flags)
}

fn help(args: &[&str]) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_stickwhirl"))
        .args(args)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "stickwhirl {args:?} fails: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

#[test]
fn every_command_and_flag_readme_names_exists() {
    let lines: Vec<Vec<String>> = code_lines(&readme())
        .iter()
        .filter_map(|l| stickwhirl_words(l))
        .collect();
    assert!(
        lines.len() >= 5,
        "README shows only {} command lines",
        lines.len()
    );
    let top = help(&["--help"]);
    let mut commands = std::collections::BTreeSet::new();
    for words in &lines {
        let (command, flags) = command_and_flags(words);
        let text = match &command {
            Some(c) => {
                assert!(
                    top.contains(&format!("  {c} ")),
                    "README names `stickwhirl {c}`, which the CLI does not have"
                );
                commands.insert(c.clone());
                help(&[c, "--help"])
            }
            None => top.clone(),
        };
        for f in flags {
            let global = f == "--session" && top.contains("--session");
            assert!(
                global || text.contains(&format!("{f} ")) || text.contains(&format!("{f}\n")),
                "README: `stickwhirl {}` has no flag {f}",
                command.as_deref().unwrap_or("")
            );
        }
    }
    // Every command of the CLI gets its worked example.
    for c in ["simulate", "diagram", "sweep", "analytics", "check"] {
        assert!(
            commands.contains(c),
            "README shows no `stickwhirl {c}` line"
        );
    }
}

#[test]
fn readme_gives_the_two_commands_and_ci_runs_its_test_command() {
    let text = readme();
    let lines = code_lines(&text);
    let has = |cmd: &str| lines.iter().any(|l| l.starts_with(cmd));
    assert!(
        has("cargo run --release"),
        "README lacks `cargo run --release`"
    );
    assert!(
        has("cargo test --workspace"),
        "README lacks `cargo test --workspace`"
    );
    let ci = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/.ci/run")).unwrap();
    assert!(ci.lines().any(|l| l.trim() == "cargo test --workspace"));
    let n = text.lines().count();
    assert!(
        (150..=260).contains(&n),
        "README has {n} lines: a guide is 150–250"
    );
}

#[test]
fn the_parser_finds_a_flag_the_cli_lacks() {
    // The check above must be able to fail: a made-up flag is caught.
    let words = stickwhirl_words("stickwhirl diagram --figure 9 --no-such-flag").unwrap();
    let (command, flags) = command_and_flags(&words);
    assert_eq!(command.as_deref(), Some("diagram"));
    let text = help(&["diagram", "--help"]);
    assert!(flags.contains(&"--figure".to_string()) && text.contains("--figure "));
    assert!(!text.contains("--no-such-flag"));
    let words =
        stickwhirl_words("$ cargo run --release -- --session s.yaml diagram --svg f.svg").unwrap();
    assert_eq!(
        command_and_flags(&words),
        (
            Some("diagram".to_string()),
            vec!["--session".to_string(), "--svg".to_string()]
        )
    );
}

/// README's worked examples with the output it shows: the `$ stickwhirl …` line and the
/// lines after it up to the next command or the end of the block.
fn examples(text: &str) -> Vec<(Vec<String>, Vec<String>)> {
    let mut out: Vec<(Vec<String>, Vec<String>)> = Vec::new();
    for line in code_lines(text) {
        if let Some(words) = line
            .starts_with("$ ")
            .then(|| stickwhirl_words(&line))
            .flatten()
        {
            out.push((words, Vec::new()));
            continue;
        }
        if let Some((_, shown)) = out.last_mut() {
            shown.push(line);
        }
    }
    out
}

/// The examples that finish in a second or so are re-run and must print what README shows
/// (a line ending in `[…]` is shown cut: its start must match; a line `[…]` stands for lines
/// left out). The sweep and Fig. 9 take too long to re-run here: the sweep's rows are
/// re-measured by tests/doc_numbers (`sweep.rs`, with `--no-match`), Fig. 9's numbers by
/// its `fig9.rs`.
#[test]
fn readme_examples_print_what_readme_shows() {
    let dir = tempfile::tempdir().unwrap();
    let mut checked = 0;
    for (words, shown) in examples(&readme()) {
        let slow = words.iter().any(|w| w == "sweep" || w == "9");
        if slow || shown.is_empty() {
            continue;
        }
        let out = Command::new(env!("CARGO_BIN_EXE_stickwhirl"))
            .args(&words)
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{words:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let printed = String::from_utf8_lossy(&out.stdout).into_owned();
        for line in shown.iter().filter(|l| !l.starts_with("[…")) {
            let ok = match line.strip_suffix(" […]") {
                Some(start) => printed
                    .lines()
                    .any(|p| p.trim_end().starts_with(start.trim())),
                None => printed.lines().any(|p| p.trim() == line.trim()),
            };
            assert!(
                ok,
                "README shows `{line}` for {words:?}; the command printed:\n{printed}"
            );
        }
        checked += 1;
    }
    assert!(checked >= 4, "only {checked} examples re-run");
}
