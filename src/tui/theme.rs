//! Colours that degrade: truecolor where the terminal says so (`COLORTERM`), the 256-colour
//! cube where `TERM` has `256color`, the 16 ANSI colours otherwise, and none at all with
//! `NO_COLOR` (then emphasis is bold/reverse/underline, and branches are told apart by
//! their labels and dash patterns, which never depend on colour).

use ratatui::style::{Color, Modifier, Style};

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Depth {
    None,
    Ansi16,
    Ansi256,
    TrueColor,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Theme {
    pub depth: Depth,
}

/// The branch palette of the SVG figures (plot::diagram), so both drawings agree.
const PALETTE: [(u8, u8, u8); 8] = [
    (31, 119, 180),
    (214, 39, 40),
    (44, 160, 44),
    (148, 103, 189),
    (255, 127, 14),
    (140, 86, 75),
    (23, 190, 207),
    (127, 127, 127),
];

/// The nearest of the 16 colours, chosen by hand for the palette above.
const PALETTE_16: [Color; 8] = [
    Color::Blue,
    Color::Red,
    Color::Green,
    Color::Magenta,
    Color::Yellow,
    Color::LightRed,
    Color::Cyan,
    Color::Gray,
];

impl Theme {
    /// From the environment: `NO_COLOR`, `COLORTERM`, `TERM`.
    pub fn detect() -> Theme {
        let var = |k: &str| std::env::var(k).unwrap_or_default();
        Theme::from_env(
            std::env::var_os("NO_COLOR").is_some_and(|v| !v.is_empty()),
            &var("COLORTERM"),
            &var("TERM"),
        )
    }

    pub fn from_env(no_color: bool, colorterm: &str, term: &str) -> Theme {
        let depth = if no_color {
            Depth::None
        } else if matches!(colorterm, "truecolor" | "24bit") {
            Depth::TrueColor
        } else if term.contains("256color") {
            Depth::Ansi256
        } else {
            Depth::Ansi16
        };
        Theme { depth }
    }

    fn rgb(&self, (r, g, b): (u8, u8, u8), ansi: Color) -> Color {
        match self.depth {
            Depth::None => Color::Reset,
            Depth::Ansi16 => ansi,
            Depth::Ansi256 => {
                let q = |v: u8| ((v as u16 * 5 + 127) / 255) as u8;
                Color::Indexed(16 + 36 * q(r) + 6 * q(g) + q(b))
            }
            Depth::TrueColor => Color::Rgb(r, g, b),
        }
    }

    /// The colour of branch `k`.
    pub fn branch(&self, k: usize) -> Color {
        self.rgb(PALETTE[k % 8], PALETTE_16[k % 8])
    }

    pub fn fg(&self, c: Color) -> Style {
        match self.depth {
            Depth::None => Style::default(),
            _ => Style::default().fg(c),
        }
    }

    /// The cursor and the selection.
    pub fn highlight(&self) -> Style {
        match self.depth {
            Depth::None => Style::default().add_modifier(Modifier::REVERSED),
            _ => Style::default()
                .fg(Color::Black)
                .bg(Color::Yellow)
                .add_modifier(Modifier::BOLD),
        }
    }

    pub fn cursor(&self) -> Style {
        match self.depth {
            Depth::None => Style::default().add_modifier(Modifier::BOLD),
            _ => Style::default()
                .fg(Color::Yellow)
                .add_modifier(Modifier::BOLD),
        }
    }

    pub fn title(&self) -> Style {
        Style::default().add_modifier(Modifier::BOLD)
    }

    pub fn error(&self) -> Style {
        match self.depth {
            Depth::None => Style::default().add_modifier(Modifier::BOLD | Modifier::UNDERLINED),
            _ => Style::default().fg(Color::Red).add_modifier(Modifier::BOLD),
        }
    }

    pub fn dim(&self) -> Style {
        match self.depth {
            Depth::None => Style::default(),
            _ => Style::default().fg(Color::DarkGray),
        }
    }

    /// Plain colours for the inspector's plots (before/after, path, circle).
    pub fn accent(&self, i: usize) -> Color {
        match self.depth {
            Depth::None => Color::Reset,
            _ => [Color::Cyan, Color::Magenta, Color::Yellow, Color::Gray][i % 4],
        }
    }
}
