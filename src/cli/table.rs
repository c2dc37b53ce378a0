//! Tables of the command line: aligned text whose columns are as wide as their widest cell
//! (so a long mode name does not push the columns apart), Markdown, or CSV for a report.

use clap::ValueEnum;
use std::io::Write;

/// How a command prints its tables.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, ValueEnum)]
pub enum TableFormat {
    /// Aligned columns for the terminal.
    #[default]
    Text,
    /// GitHub-flavoured Markdown tables.
    Md,
    /// Comma-separated values, one table after the other, separated by an empty line.
    Csv,
}

/// Alignment of a column.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Align {
    Left,
    Right,
}

/// A table: a header and rows of cells.
#[derive(Clone, Debug)]
pub struct Table {
    pub columns: Vec<(String, Align)>,
    pub rows: Vec<Vec<String>>,
}

/// Width of a cell on a terminal: characters, not bytes (ω, →, ϕ̇ take one column; a
/// combining mark takes none).
pub fn cell_width(s: &str) -> usize {
    s.chars()
        .filter(|c| !('\u{300}'..='\u{36f}').contains(c))
        .count()
}

impl Table {
    pub fn new(columns: &[(&str, Align)]) -> Table {
        Table {
            columns: columns.iter().map(|(n, a)| (n.to_string(), *a)).collect(),
            rows: Vec::new(),
        }
    }

    pub fn push(&mut self, row: Vec<String>) {
        debug_assert_eq!(row.len(), self.columns.len());
        self.rows.push(row);
    }

    /// The width of each column: its widest cell, header included.
    fn widths(&self) -> Vec<usize> {
        (0..self.columns.len())
            .map(|c| {
                self.rows
                    .iter()
                    .map(|r| cell_width(&r[c]))
                    .chain(std::iter::once(cell_width(&self.columns[c].0)))
                    .max()
                    .unwrap_or(0)
            })
            .collect()
    }

    /// One line of aligned cells.
    fn line(&self, cells: &[String], widths: &[usize], sep: &str) -> String {
        let padded: Vec<String> = cells
            .iter()
            .zip(widths)
            .zip(&self.columns)
            .map(|((cell, &w), (_, align))| {
                let pad = " ".repeat(w - cell_width(cell));
                match align {
                    Align::Left => format!("{cell}{pad}"),
                    Align::Right => format!("{pad}{cell}"),
                }
            })
            .collect();
        padded.join(sep).trim_end().to_string()
    }

    /// Write the table in `format`.
    pub fn write(&self, format: TableFormat, out: &mut impl Write) -> std::io::Result<()> {
        let header: Vec<String> = self.columns.iter().map(|(n, _)| n.clone()).collect();
        match format {
            TableFormat::Text => {
                let w = self.widths();
                writeln!(out, "{}", self.line(&header, &w, "  "))?;
                for r in &self.rows {
                    writeln!(out, "{}", self.line(r, &w, "  "))?;
                }
            }
            TableFormat::Md => {
                let esc = |s: &String| s.replace('|', "\\|");
                let row = |cells: &[String]| {
                    format!(
                        "| {} |",
                        cells.iter().map(esc).collect::<Vec<_>>().join(" | ")
                    )
                };
                writeln!(out, "{}", row(&header))?;
                let rule: Vec<&str> = self
                    .columns
                    .iter()
                    .map(|(_, a)| if *a == Align::Right { "---:" } else { "---" })
                    .collect();
                writeln!(out, "|{}|", rule.join("|"))?;
                for r in &self.rows {
                    writeln!(out, "{}", row(r))?;
                }
            }
            TableFormat::Csv => {
                writeln!(out, "{}", csv_line(&header))?;
                for r in &self.rows {
                    writeln!(out, "{}", csv_line(r))?;
                }
            }
        }
        Ok(())
    }
}

/// One CSV record (RFC 4180: a field with a comma, a quote or a line break is quoted, its
/// quotes doubled).
fn csv_line(cells: &[String]) -> String {
    cells
        .iter()
        .map(|c| {
            if c.contains([',', '"', '\n', '\r']) {
                format!("\"{}\"", c.replace('"', "\"\""))
            } else {
                c.clone()
            }
        })
        .collect::<Vec<_>>()
        .join(",")
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sample() -> Table {
        let mut t = Table::new(&[("branch", Align::Left), ("points", Align::Right)]);
        t.push(vec!["e1a".into(), "52".into()]);
        t.push(vec!["bit slip+ | wall rolling, long".into(), "472".into()]);
        t
    }

    fn text(t: &Table, f: TableFormat) -> String {
        let mut out = Vec::new();
        t.write(f, &mut out).unwrap();
        String::from_utf8(out).unwrap()
    }

    #[test]
    fn text_columns_line_up_for_a_long_cell() {
        let s = text(&sample(), TableFormat::Text);
        let ends: Vec<usize> = s.lines().map(cell_width).collect();
        assert!(ends.iter().all(|&e| e == ends[0]), "{s}");
    }

    #[test]
    fn markdown_escapes_bars_and_csv_quotes_commas() {
        let md = text(&sample(), TableFormat::Md);
        assert!(md.contains("bit slip+ \\| wall rolling, long"), "{md}");
        assert!(md.lines().nth(1) == Some("|---|---:|"), "{md}");
        let csv = text(&sample(), TableFormat::Csv);
        assert_eq!(
            csv.lines().nth(2),
            Some("\"bit slip+ | wall rolling, long\",472")
        );
    }
}
