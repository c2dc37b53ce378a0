//! What the doc tests share: reading a doc and its sections, running the binary, and
//! printing a computed number the way the docs print it.

use std::path::Path;
use std::process::Command;

pub fn read(doc: &str) -> String {
    std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join(doc)).unwrap()
}

/// What `stickwhirl ARGS` prints on stdout, run in `dir`, with the shipped session.
pub fn run(args: &[String], dir: &Path) -> String {
    let mut with = vec!["--session".to_string(), session_path()];
    with.extend_from_slice(args);
    run_as_given(&with, dir)
}

/// What `stickwhirl ARGS` prints on stdout, run in `dir` with the arguments as given (no
/// --session: `curve` would store its curve there; in a folder without sessions/ the
/// built-in Appendix C parameters, the shipped session's).
pub fn run_as_given(args: &[String], dir: &Path) -> String {
    let out = Command::new(env!("CARGO_BIN_EXE_stickwhirl"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("the binary runs");
    assert!(
        out.status.success(),
        "stickwhirl {}: {}",
        args.join(" "),
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8_lossy(&out.stdout).into_owned()
}

/// `run` with string slices.
pub fn run_str(args: &[&str], dir: &Path) -> String {
    run(&args.iter().map(|s| s.to_string()).collect::<Vec<_>>(), dir)
}

pub fn session_path() -> String {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("sessions/leine2002.yaml")
        .display()
        .to_string()
}

/// The file `name` in `dir`, parsed from YAML.
pub fn yaml<T: serde::de::DeserializeOwned>(dir: &Path, name: &str) -> T {
    let text = std::fs::read_to_string(dir.join(name)).unwrap();
    yaml_serde::from_str(&text).unwrap_or_else(|e| panic!("{name}: {e}"))
}

/// `v` with `decimals` places, as the docs print ω and other fixed-point numbers.
pub fn fixed(v: f64, decimals: usize) -> String {
    format!("{v:.decimals$}")
}

/// |v| with `sig` significant digits in the docs' form `7.7·10⁻⁹`.
pub fn sci(v: f64, sig: usize) -> String {
    let s = format!("{:.*e}", sig - 1, v.abs());
    let (mantissa, exp) = s.split_once('e').unwrap();
    let sup: String = exp
        .chars()
        .map(|c| match c {
            '-' => '⁻',
            d => "⁰¹²³⁴⁵⁶⁷⁸⁹"
                .chars()
                .nth(d.to_digit(10).unwrap() as usize)
                .unwrap(),
        })
        .collect();
    format!("{mantissa}·10{sup}")
}

/// A section of a doc: from its heading to the next heading.
pub struct Section {
    name: String,
    text: String,
}

impl Section {
    /// The section of `doc` whose heading line starts with `heading`.
    pub fn of(doc: &str, heading: &str) -> Section {
        let text = read(doc);
        let at = text
            .find(&format!("\n{heading}"))
            .unwrap_or_else(|| panic!("{doc} has no heading {heading:?}"))
            + 1;
        let body = at + text[at..].find('\n').unwrap() + 1;
        let end = text[body..]
            .find("\n#")
            .map_or(text.len(), |i| body + i + 1);
        Section::from_text(&format!("{doc}, {heading}"), &text[at..end])
    }

    /// A section of the text given. Line breaks and runs of spaces are one space, so a
    /// number may be looked up with the words around it wherever the doc breaks its lines.
    pub fn from_text(name: &str, text: &str) -> Section {
        Section {
            name: name.to_string(),
            text: text.split_whitespace().collect::<Vec<_>>().join(" "),
        }
    }

    /// The section names the command (or test) `how` that gives its numbers.
    pub fn names(&self, how: &str) {
        assert!(
            self.text.contains(how),
            "{}: does not name `{how}`",
            self.name
        );
    }

    /// The section's text, its whitespace made single spaces.
    pub fn text(&self) -> &str {
        &self.text
    }

    /// The section shows `shown`, the computed `what` printed as the section prints it.
    pub fn shows(&self, what: &str, shown: &str) {
        assert!(
            self.text.contains(shown),
            "{}: {what} is {shown} as computed, which the section does not show",
            self.name
        );
    }
}
