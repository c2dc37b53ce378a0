//! Standard output of the commands. Two rules hold for everything printed:
//! - no raw control character from input data reaches the terminal (a session name such
//!   as `"\e]0;…\a"` would otherwise drive it): C0 controls other than newline and tab,
//!   DEL and the C1 range are printed escaped, as `\u{1b}`;
//! - a failed write is an error exit (`stickwhirl diagram > /dev/full` must not exit 0
//!   with the output lost), except a closed pipe (`stickwhirl … | head`), which only
//!   means nobody reads any more.

use std::io::Write;
use std::sync::Mutex;

/// The first write error on stdout (other than a closed pipe), kept for the exit status.
static FAILED: Mutex<Option<String>> = Mutex::new(None);

/// Standard output, filtered and watched; use it as any `Write`.
pub struct Out(std::io::Stdout);

/// The commands' standard output.
pub fn stdout() -> Out {
    Out(std::io::stdout())
}

/// `text` with every control character but newline and tab escaped.
pub fn printable(text: &str) -> std::borrow::Cow<'_, str> {
    let bad = |c: char| c.is_control() && c != '\n' && c != '\t';
    if !text.chars().any(bad) {
        return text.into();
    }
    text.chars()
        .map(|c| match bad(c) {
            true => c.escape_unicode().to_string(),
            false => c.to_string(),
        })
        .collect::<String>()
        .into()
}

impl Write for Out {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        let text = String::from_utf8_lossy(buf);
        let result = self.0.write_all(printable(&text).as_bytes());
        note(&result);
        result.map(|()| buf.len())
    }
    fn flush(&mut self) -> std::io::Result<()> {
        let result = self.0.flush();
        note(&result);
        result
    }
}

fn note(result: &std::io::Result<()>) {
    if let Err(e) = result
        && e.kind() != std::io::ErrorKind::BrokenPipe
    {
        let mut failed = FAILED.lock().unwrap_or_else(|p| p.into_inner());
        failed.get_or_insert_with(|| e.to_string());
    }
}

/// At the end of a command: flush, and fail if any write to stdout failed.
pub fn finish() -> anyhow::Result<()> {
    let _ = stdout().flush();
    match FAILED.lock().unwrap_or_else(|p| p.into_inner()).as_ref() {
        Some(e) => Err(anyhow::anyhow!(
            "the output could not be written to stdout: {e}"
        )),
        None => Ok(()),
    }
}

#[cfg(test)]
mod tests {
    #[test]
    fn control_characters_are_escaped() {
        assert_eq!(super::printable("a\tb\nc"), "a\tb\nc");
        assert_eq!(
            super::printable("x\u{1b}]0;t\u{7}\u{9b}y"),
            "x\\u{1b}]0;t\\u{7}\\u{9b}y"
        );
    }
}
