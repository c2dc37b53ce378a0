//! The input gate: how every file the program reads comes in. A file is opened without
//! blocking, refused unless it is a regular file (a device such as `/dev/zero`, a FIFO or
//! a socket never reaches the reader), read up to a cap whatever size it reports, and its
//! nesting is measured by the YAML scanner itself before the parser builds anything.
//!
//! Why the scanner and not a hand-written count: the parser's time grows with the square
//! of the nesting depth (each token is checked against every open level), so a file must
//! be refused before it is parsed; a hand-written scan has to guess where quoted strings
//! start (`it's: [[[` is a plain key, not a quote), and every wrong guess is a bypass. The
//! scanner of libyaml is the one the parser runs, so its tokens are the parser's; stopping
//! at the first level past the limit keeps the scan linear.

use std::io::Read;
use std::path::Path;

/// Why a file did not pass the gate (the caller adds the path).
#[derive(Debug)]
pub enum Refusal {
    /// Opening or reading failed.
    Io(std::io::Error),
    /// Not a regular file, too large, not text, too deeply nested.
    Invalid {
        line: Option<usize>,
        message: String,
    },
}

fn invalid(line: Option<usize>, message: String) -> Refusal {
    Refusal::Invalid { line, message }
}

/// The text of the file at `path`: a regular file of at most `cap` bytes, in UTF-8.
pub fn read_text(path: &Path, cap: u64) -> Result<String, Refusal> {
    read_text_timed(path, cap).map(|(text, _)| text)
}

/// [`read_text`], and the modification time of the file that was read (from the open
/// file, so it is the time of these bytes' file even if the path is swapped meanwhile).
pub fn read_text_timed(
    path: &Path,
    cap: u64,
) -> Result<(String, Option<std::time::SystemTime>), Refusal> {
    use std::os::unix::fs::OpenOptionsExt;
    // Non-blocking, so that opening a FIFO with no writer returns at once (a regular file
    // ignores the flag); the type is then read from the open file, not from the path, so a
    // path swapped in between cannot slip a device past the check.
    let file = std::fs::OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NONBLOCK | libc::O_NOCTTY)
        .open(path)
        .map_err(Refusal::Io)?;
    let meta = file.metadata().map_err(Refusal::Io)?;
    let (kind, modified) = (meta.file_type(), meta.modified().ok());
    if !kind.is_file() {
        return Err(invalid(
            None,
            format!("is {}, not a regular file", describe(kind)),
        ));
    }
    // Sized from the reported length (at most the cap), so that reading a file near the
    // cap does not double the buffer past it; a wrong report only costs a reallocation.
    let reported = meta.len().min(cap) as usize;
    let mut bytes = Vec::with_capacity(reported + 1);
    // Never more than cap + 1 bytes, whatever the file system says the size is (a file
    // can grow while it is read, and /proc files report 0).
    file.take(cap + 1)
        .read_to_end(&mut bytes)
        .map_err(Refusal::Io)?;
    if bytes.len() as u64 > cap {
        return Err(invalid(
            None,
            format!("the file is larger than {cap} bytes, the most a session may have"),
        ));
    }
    let text = String::from_utf8(bytes)
        .map_err(|e| invalid(None, format!("the file is not UTF-8 text: {e}")))?;
    Ok((text, modified))
}

fn describe(kind: std::fs::FileType) -> &'static str {
    use std::os::unix::fs::FileTypeExt;
    if kind.is_dir() {
        "a folder"
    } else if kind.is_fifo() {
        "a FIFO (named pipe)"
    } else if kind.is_char_device() || kind.is_block_device() {
        "a device"
    } else if kind.is_socket() {
        "a socket"
    } else {
        "a special file"
    }
}

/// Refuse nesting deeper than `max` levels, counting every collection the scanner opens
/// (flow `[`/`{` and block sequences/mappings alike), at the line where it goes too deep.
/// A text the scanner cannot tokenise is let through: the parser then reports the same
/// error with its line, and it stopped at the same place.
pub fn check_nesting(text: &str, max: usize) -> Result<(), Refusal> {
    check_shape(text, max, usize::MAX)
}

/// [`check_nesting`], and refuse a text of more than `max_tokens` tokens (keys, values,
/// brackets, entries). The parser keeps every event of a document in memory at once
/// (about 100 bytes each besides the text), so the count of tokens, not the size of the
/// file, is what bounds the memory a load takes: `[0,0,0,…]` is one event per two bytes.
pub fn check_shape(text: &str, max: usize, max_tokens: usize) -> Result<(), Refusal> {
    let mut scanner = Scanner::new(text);
    let mut depth = 0usize;
    let mut tokens = 0usize;
    while let Some((kind, line)) = scanner.next_token() {
        use libyaml_rs::yaml_token_type_t as T;
        tokens += 1;
        if tokens > max_tokens {
            return Err(invalid(
                Some(line),
                format!(
                    "more than {max_tokens} YAML tokens (keys, values, brackets) are refused; \
                     a session with every figure of the paper has about a tenth of that"
                ),
            ));
        }
        match kind {
            T::YAML_FLOW_SEQUENCE_START_TOKEN
            | T::YAML_FLOW_MAPPING_START_TOKEN
            | T::YAML_BLOCK_SEQUENCE_START_TOKEN
            | T::YAML_BLOCK_MAPPING_START_TOKEN => {
                depth += 1;
                if depth > max {
                    return Err(invalid(
                        Some(line),
                        format!("collections nested deeper than {max} levels are refused"),
                    ));
                }
            }
            T::YAML_FLOW_SEQUENCE_END_TOKEN
            | T::YAML_FLOW_MAPPING_END_TOKEN
            | T::YAML_BLOCK_END_TOKEN => depth = depth.saturating_sub(1),
            _ => {}
        }
    }
    Ok(())
}

/// libyaml's scanner over a text, yielding token kinds and their (1-based) lines until the
/// end of the stream or the first scanner error.
struct Scanner<'a> {
    parser: Box<std::mem::MaybeUninit<libyaml_rs::yaml_parser_t>>,
    _text: &'a str,
    done: bool,
}

impl<'a> Scanner<'a> {
    fn new(text: &'a str) -> Scanner<'a> {
        let mut parser = Box::new(std::mem::MaybeUninit::<libyaml_rs::yaml_parser_t>::uninit());
        // SAFETY: initialize fills the boxed parser (it only fails when out of memory, and
        // then the parser is marked done and never used); the input is `text`, borrowed for
        // the scanner's lifetime, so the pointer stays valid while tokens are read.
        let done = unsafe {
            let p = parser.as_mut_ptr();
            if libyaml_rs::yaml_parser_initialize(p).fail {
                true
            } else {
                libyaml_rs::yaml_parser_set_encoding(p, libyaml_rs::YAML_UTF8_ENCODING);
                libyaml_rs::yaml_parser_set_input_string(p, text.as_ptr(), text.len() as u64);
                false
            }
        };
        Scanner {
            parser,
            _text: text,
            done,
        }
    }

    fn next_token(&mut self) -> Option<(libyaml_rs::yaml_token_type_t, usize)> {
        if self.done {
            return None;
        }
        let mut token = std::mem::MaybeUninit::<libyaml_rs::yaml_token_t>::uninit();
        // SAFETY: the parser was initialised in `new` and is only used for scanning; the
        // token is zeroed and filled by `yaml_parser_scan`, read, then freed once.
        unsafe {
            let p = self.parser.as_mut_ptr();
            if libyaml_rs::yaml_parser_scan(p, token.as_mut_ptr()).fail {
                self.done = true;
                return None;
            }
            let t = token.assume_init_mut();
            let out = (t.type_, t.start_mark.line as usize + 1);
            libyaml_rs::yaml_token_delete(t);
            if out.0 == libyaml_rs::YAML_STREAM_END_TOKEN || out.0 == libyaml_rs::YAML_NO_TOKEN {
                self.done = true;
            }
            Some(out)
        }
    }
}

impl Drop for Scanner<'_> {
    fn drop(&mut self) {
        // SAFETY: `new` initialised the parser unless initialisation failed, which leaves
        // nothing to free (libyaml zeroes the parser before it can fail).
        unsafe { libyaml_rs::yaml_parser_delete(self.parser.as_mut_ptr()) }
    }
}
