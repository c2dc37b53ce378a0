//! The shipped default session as a user's own copy: the `shipped: true` marker taken out
//! (a plain copy stays a template, which the notebook and `curve --session` never write).
#![allow(dead_code)]

/// The text of `sessions/leine2002.yaml` without its marker line.
pub fn own_copy_text() -> String {
    let shipped = std::fs::read_to_string(
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("sessions/leine2002.yaml"),
    )
    .unwrap();
    let own: String = shipped
        .lines()
        .filter(|l| !l.starts_with("shipped:"))
        .map(|l| format!("{l}\n"))
        .collect();
    assert_ne!(own, shipped, "the shipped session carries its marker");
    own
}
