//! Karel world files (`.world`, `spec/language.md` §5): the [`World`] value, its parser and printer, and
//! the diagnostics a malformed file produces.
//!
//! Error codes (one per [`WorldErrorKind`]; each is a diagnostic with the line and column):
//!
//! - `E0401` unknown directive: `heroes 1 1 east`, or a grid row before the line `grid`
//! - `E0402` duplicate directive: a second `hero 2 2 north` line
//! - `E0403` wrong number of arguments: `hero 1 1` (the facing is missing), `grid 5`
//! - `E0404` bad number: `hero x 1 east`, `max_steps -3`, `hero 99999999999999999999 1 east`
//! - `E0405` bad facing: `hero 1 1 up` (expected `north`, `east`, `south` or `west`)
//! - `E0406` unknown task: `task mazes`, `task randomMaze`
//! - `E0407` no grid: the file has no line `grid`
//! - `E0408` empty grid: the line `grid` is not followed by any row
//! - `E0409` bad cell: `#..x..#` (a cell is `#`, `.` or `1`-`9`)
//! - `E0410` ragged rows: a row of 11 cells under a first row of 12
//! - `E0411` too large: more than 1024 rows or columns, or `max_steps` above 1000000000
//! - `E0412` no hero: the file has no `hero` line
//! - `E0413` hero outside the grid: `hero 20 1 east` on a 12×12 grid
//! - `E0414` hero on a wall: `hero 0 0 east`
//! - `E0415` open border: a `.` or a marker in the first or last row or column
//! - `E0416` task requirement: the world lacks what its task reads, e.g. a maze without a goal marker,
//!   a stairClimber with two marked cells, a doorKey world that is not 8×8
//! - `E0417` task mismatch: `task maze` in the file but `--task topOff` on the command line
//! - `E0418` no task: neither the file (`task ...`) nor the command line names a task

use super::task::Task;
use crate::diag::{did_you_mean, Diagnostic, IntoDiagnostic};
pub use crate::domains::geom::Dir;
use crate::span::{FileId, Span};
use crate::worldtext::{self, Word};

/// The largest number of rows or columns a world may have.
pub const MAX_SIDE: usize = 1024;
/// The largest `max_steps` a world file may set.
pub const MAX_STEPS_CAP: u64 = 1_000_000_000;

/// One Karel state: the grid (walls and marker counts), the hero, and the optional `task` and
/// `max_steps` of a world file.
///
/// The grid is stored row-major; the hero is always inside the grid (the constructors and setters keep
/// that invariant), but it may stand on a wall or the border may be open in a hand-built world:
/// [`World::validate`] reports that, and the Karel domain treats everything outside the grid as wall.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct World {
    rows: usize,
    cols: usize,
    walls: Vec<bool>,
    markers: Vec<u32>,
    hero_row: usize,
    hero_col: usize,
    facing: Dir,
    /// The task whose reward applies (`task` line), if the world names one.
    pub task: Option<Task>,
    /// Overrides the task's budget (`max_steps` line).
    pub max_steps: Option<u64>,
}

impl World {
    /// A room of `rows × cols` cells (each clamped to `3..=MAX_SIDE`) whose outer border is wall, with no
    /// markers, the hero at (1, 1) facing east.
    pub fn new(rows: usize, cols: usize) -> World {
        let rows = rows.clamp(3, MAX_SIDE);
        let cols = cols.clamp(3, MAX_SIDE);
        let mut walls = vec![false; rows * cols];
        for r in 0..rows {
            for c in 0..cols {
                if r == 0 || c == 0 || r + 1 == rows || c + 1 == cols {
                    if let Some(w) = walls.get_mut(r * cols + c) {
                        *w = true;
                    }
                }
            }
        }
        World {
            rows,
            cols,
            walls,
            markers: vec![0; rows * cols],
            hero_row: 1,
            hero_col: 1,
            facing: Dir::East,
            task: None,
            max_steps: None,
        }
    }

    /// Builds a world from row strings in the file's grid notation (`#`, `.`, `1`-`9`); `None` if the
    /// rows are empty, ragged, too large or hold another character.
    pub fn from_rows(rows: &[&str]) -> Option<World> {
        let cols = rows.first()?.len();
        if rows.len() > MAX_SIDE || cols == 0 || cols > MAX_SIDE {
            return None;
        }
        let mut walls = Vec::with_capacity(rows.len() * cols);
        let mut markers = Vec::with_capacity(rows.len() * cols);
        for row in rows {
            if row.len() != cols {
                return None;
            }
            for b in row.bytes() {
                let (w, m) = cell_of(b)?;
                walls.push(w);
                markers.push(m);
            }
        }
        Some(World {
            rows: rows.len(),
            cols,
            walls,
            markers,
            hero_row: 0,
            hero_col: 0,
            facing: Dir::East,
            task: None,
            max_steps: None,
        })
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn cols(&self) -> usize {
        self.cols
    }

    fn index(&self, row: usize, col: usize) -> Option<usize> {
        (row < self.rows && col < self.cols).then(|| row * self.cols + col)
    }

    /// Whether `(row, col)` is wall; everything outside the grid is wall.
    pub fn is_wall(&self, row: usize, col: usize) -> bool {
        self.index(row, col)
            .and_then(|i| self.walls.get(i).copied())
            .unwrap_or(true)
    }

    /// The marker count of `(row, col)`; 0 outside the grid.
    pub fn markers(&self, row: usize, col: usize) -> u32 {
        self.index(row, col)
            .and_then(|i| self.markers.get(i).copied())
            .unwrap_or(0)
    }

    /// Sets a wall; returns false (and changes nothing) outside the grid.
    pub fn set_wall(&mut self, row: usize, col: usize, wall: bool) -> bool {
        match self.index(row, col).and_then(|i| self.walls.get_mut(i)) {
            Some(w) => {
                *w = wall;
                true
            }
            None => false,
        }
    }

    /// Sets a marker count; returns false (and changes nothing) outside the grid.
    pub fn set_markers(&mut self, row: usize, col: usize, count: u32) -> bool {
        match self.index(row, col).and_then(|i| self.markers.get_mut(i)) {
            Some(m) => {
                *m = count;
                true
            }
            None => false,
        }
    }

    /// `(row, col, facing)` of the hero.
    pub fn hero(&self) -> (usize, usize, Dir) {
        (self.hero_row, self.hero_col, self.facing)
    }

    /// Places the hero; returns false (and changes nothing) outside the grid.
    pub fn set_hero(&mut self, row: usize, col: usize, facing: Dir) -> bool {
        if self.index(row, col).is_none() {
            return false;
        }
        self.hero_row = row;
        self.hero_col = col;
        self.facing = facing;
        true
    }

    /// All cells, row-major, as `(row, col)`.
    pub fn cells(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        let cols = self.cols;
        (0..self.rows * cols).map(move |i| (i / cols, i % cols))
    }

    /// The number of cells holding at least one marker.
    pub fn marked_cells(&self) -> usize {
        self.markers.iter().filter(|&&m| m > 0).count()
    }

    /// Whether every marker count fits the file format (at most 9), so that `to_text` is lossless.
    pub fn fits_text_format(&self) -> bool {
        self.markers.iter().all(|&m| m <= 9)
    }

    /// The world file for this state. Marker counts above 9 cannot be written in the format and are
    /// written as 9 (see [`World::fits_text_format`]); otherwise `parse(to_text(w)) == w`.
    pub fn to_text(&self) -> String {
        let mut out = String::with_capacity((self.cols + 1) * self.rows + 64);
        if let Some(t) = self.task {
            out.push_str("task ");
            out.push_str(t.name());
            out.push('\n');
        }
        out.push_str(&format!(
            "hero {} {} {}\n",
            self.hero_row, self.hero_col, self.facing
        ));
        if let Some(m) = self.max_steps {
            out.push_str(&format!("max_steps {m}\n"));
        }
        out.push_str("grid\n");
        for r in 0..self.rows {
            for c in 0..self.cols {
                out.push(cell_char(self.is_wall(r, c), self.markers(r, c)));
            }
            out.push('\n');
        }
        out
    }

    /// Parses a world file. `file` is the id the returned error's span points into.
    pub fn parse(text: &str, file: FileId) -> Result<World, WorldError> {
        World::parse_spanned(text, file).map(|(w, _)| w)
    }

    /// Parses a world file and also returns where its parts are, for later diagnostics (the task checks
    /// of [`Task::check_world`]).
    pub fn parse_spanned(text: &str, file: FileId) -> Result<(World, WorldSpans), WorldError> {
        Parser { text, file }.parse()
    }

    /// The checks that do not depend on a task, for a world built in code: the hero stands on a free cell
    /// and the outer border is wall. (`parse` makes them too.)
    pub fn validate(&self, spans: &WorldSpans) -> Result<(), WorldError> {
        if self.is_wall(self.hero_row, self.hero_col) {
            return Err(WorldError::new(
                spans.hero_or_grid(),
                WorldErrorKind::HeroOnWall {
                    row: self.hero_row,
                    col: self.hero_col,
                },
            )
            .with_related(spans.cell(self.hero_row, self.hero_col)));
        }
        for (r, c) in self.cells() {
            let border = r == 0 || c == 0 || r + 1 == self.rows || c + 1 == self.cols;
            if border && !self.is_wall(r, c) {
                return Err(WorldError::new(
                    spans.cell(r, c),
                    WorldErrorKind::OpenBorder { row: r, col: c },
                ));
            }
        }
        Ok(())
    }
}

fn cell_of(b: u8) -> Option<(bool, u32)> {
    match b {
        b'#' => Some((true, 0)),
        b'.' => Some((false, 0)),
        b'1'..=b'9' => Some((false, u32::from(b - b'0'))),
        _ => None,
    }
}

fn cell_char(wall: bool, markers: u32) -> char {
    if wall {
        '#'
    } else if markers == 0 {
        '.'
    } else {
        char::from(b'0' + markers.min(9) as u8)
    }
}

/// Where the parts of a parsed world file are (byte offsets into the file), for diagnostics found after
/// parsing. [`WorldSpans::none`] gives spans for a world that has no file.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct WorldSpans {
    pub file: FileId,
    /// The `task` line's name.
    pub task: Option<Span>,
    /// The `hero` line.
    pub hero: Option<Span>,
    /// The `max_steps` line's number.
    pub max_steps: Option<Span>,
    /// The line `grid`.
    pub grid: Span,
    /// The byte offset of each grid row's first cell.
    pub row_starts: Vec<usize>,
}

impl WorldSpans {
    /// Spans for a world that was not read from a file (all empty at offset 0 of `file`).
    pub fn none(file: FileId) -> WorldSpans {
        WorldSpans {
            file,
            ..WorldSpans::default()
        }
    }

    /// The span of one grid cell (the grid line if the cell is not in the file).
    pub fn cell(&self, row: usize, col: usize) -> Span {
        match self.row_starts.get(row) {
            Some(&s) => Span::new(self.file, s + col, s + col + 1),
            None => self.grid,
        }
    }

    /// The span of a whole grid row (the grid line if the row is not in the file).
    pub fn row(&self, row: usize, cols: usize) -> Span {
        match self.row_starts.get(row) {
            Some(&s) => Span::new(self.file, s, s + cols),
            None => self.grid,
        }
    }

    fn hero_or_grid(&self) -> Span {
        self.hero.unwrap_or(self.grid)
    }
}

/// What is wrong with a world file (or with a world for its task).
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
pub enum WorldErrorKind {
    #[error("unknown directive `{0}`")]
    UnknownDirective(String),
    #[error("`{0}` is given twice")]
    DuplicateDirective(&'static str),
    #[error("`{directive}` takes {expected}, found {found} argument(s)")]
    WrongArgCount {
        directive: &'static str,
        expected: &'static str,
        found: usize,
    },
    #[error("`{text}` is not a valid {what}")]
    BadNumber { what: &'static str, text: String },
    #[error("`{0}` is not a facing")]
    BadFacing(String),
    #[error("unknown task `{name}`")]
    UnknownTask {
        name: String,
        suggestion: Option<&'static str>,
    },
    #[error("the world has no grid")]
    MissingGrid,
    #[error("the grid has no rows")]
    EmptyGrid,
    #[error("`{0}` is not a grid cell")]
    BadCell(char),
    #[error("grid row {row} has {found} cells, but the first row has {expected}")]
    RaggedRow {
        row: usize,
        expected: usize,
        found: usize,
    },
    #[error("the {what} is too large ({found}; at most {max})")]
    TooLarge {
        what: &'static str,
        found: u64,
        max: u64,
    },
    #[error("the world has no hero")]
    MissingHero,
    #[error("the hero at ({row}, {col}) is outside the {rows}×{cols} grid")]
    HeroOutside {
        row: usize,
        col: usize,
        rows: usize,
        cols: usize,
    },
    #[error("the hero at ({row}, {col}) stands on a wall")]
    HeroOnWall { row: usize, col: usize },
    #[error("the outer border is open at ({row}, {col})")]
    OpenBorder { row: usize, col: usize },
    #[error("this world cannot be used for task `{}`: {message}", task.name())]
    TaskRequirement {
        task: Task,
        message: String,
        hint: String,
    },
    #[error("the world is for task `{}`, not `{}`", world.name(), requested.name())]
    TaskMismatch { world: Task, requested: Task },
    #[error("no task is given for this world")]
    NoTask,
}

impl WorldErrorKind {
    /// The stable diagnostic code of this kind.
    pub fn code(&self) -> &'static str {
        match self {
            WorldErrorKind::UnknownDirective(_) => "E0401",
            WorldErrorKind::DuplicateDirective(_) => "E0402",
            WorldErrorKind::WrongArgCount { .. } => "E0403",
            WorldErrorKind::BadNumber { .. } => "E0404",
            WorldErrorKind::BadFacing(_) => "E0405",
            WorldErrorKind::UnknownTask { .. } => "E0406",
            WorldErrorKind::MissingGrid => "E0407",
            WorldErrorKind::EmptyGrid => "E0408",
            WorldErrorKind::BadCell(_) => "E0409",
            WorldErrorKind::RaggedRow { .. } => "E0410",
            WorldErrorKind::TooLarge { .. } => "E0411",
            WorldErrorKind::MissingHero => "E0412",
            WorldErrorKind::HeroOutside { .. } => "E0413",
            WorldErrorKind::HeroOnWall { .. } => "E0414",
            WorldErrorKind::OpenBorder { .. } => "E0415",
            WorldErrorKind::TaskRequirement { .. } => "E0416",
            WorldErrorKind::TaskMismatch { .. } => "E0417",
            WorldErrorKind::NoTask => "E0418",
        }
    }

    fn label(&self) -> String {
        match self {
            WorldErrorKind::UnknownDirective(_) => "not a directive".into(),
            WorldErrorKind::DuplicateDirective(_) => "given again here".into(),
            WorldErrorKind::WrongArgCount { expected, .. } => format!("expected {expected}"),
            WorldErrorKind::BadNumber { what, .. } => format!("expected a {what}"),
            WorldErrorKind::BadFacing(_) => "expected north, east, south or west".into(),
            WorldErrorKind::UnknownTask { .. } => "not a Karel task".into(),
            WorldErrorKind::MissingGrid => "the file ends without a line `grid`".into(),
            WorldErrorKind::EmptyGrid => "no rows follow".into(),
            WorldErrorKind::BadCell(_) => "unknown cell".into(),
            WorldErrorKind::RaggedRow { found, .. } => format!("this row has {found} cells"),
            WorldErrorKind::TooLarge { .. } => "too large".into(),
            WorldErrorKind::MissingHero => {
                "the grid starts here, but no `hero` line came before it".into()
            }
            WorldErrorKind::HeroOutside { .. } => "outside the grid".into(),
            WorldErrorKind::HeroOnWall { .. } => "the hero is placed here".into(),
            WorldErrorKind::OpenBorder { .. } => "a border cell that is not `#`".into(),
            WorldErrorKind::TaskRequirement { .. } => "here".into(),
            WorldErrorKind::TaskMismatch { .. } => "the world's task".into(),
            WorldErrorKind::NoTask => "this world names no task".into(),
        }
    }

    fn hint(&self) -> String {
        match self {
            WorldErrorKind::UnknownDirective(_) => "the directives are `task`, `hero`, `max_steps` and `grid`; grid rows come after the line `grid`".into(),
            WorldErrorKind::DuplicateDirective(d) => format!("keep one `{d}` line"),
            WorldErrorKind::WrongArgCount { directive, .. } => match *directive {
                "hero" => "write `hero ROW COL FACING`, e.g. `hero 10 1 east`".into(),
                "task" => "write `task NAME`, e.g. `task maze`".into(),
                "max_steps" => "write `max_steps N`, e.g. `max_steps 100`".into(),
                _ => "write `grid` alone on its line; the rows follow on the next lines".into(),
            },
            WorldErrorKind::BadNumber { .. } => "write a non-negative whole number in decimal digits".into(),
            WorldErrorKind::BadFacing(_) => "the facing is one of `north`, `east`, `south`, `west`".into(),
            WorldErrorKind::UnknownTask { suggestion, .. } => match suggestion {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("the Karel tasks are {}", task_list()),
            },
            WorldErrorKind::MissingGrid => "add a line `grid` followed by the rows, e.g. `#####`, `#...#`, `#####`".into(),
            WorldErrorKind::EmptyGrid => "write the rows after `grid`, top to bottom: `#` wall, `.` empty, `1`-`9` markers".into(),
            WorldErrorKind::BadCell(_) => "a cell is `#` (wall), `.` (empty) or `1`-`9` (that many markers); directives must come before `grid`".into(),
            WorldErrorKind::RaggedRow { .. } => "every row of the grid must have the same number of cells".into(),
            WorldErrorKind::TooLarge { .. } => format!("a world has at most {MAX_SIDE} rows and columns and a budget of at most {MAX_STEPS_CAP} steps"),
            WorldErrorKind::MissingHero => "add a line such as `hero 1 1 east` before `grid`".into(),
            WorldErrorKind::HeroOutside { rows, cols, .. } => format!("rows count from 0 to {} and columns from 0 to {}, from the top left", rows.saturating_sub(1), cols.saturating_sub(1)),
            WorldErrorKind::HeroOnWall { .. } => "place the hero on a `.` or marker cell".into(),
            WorldErrorKind::OpenBorder { .. } => "the outer border of a Karel world is wall: make the first and last row and column `#`".into(),
            WorldErrorKind::TaskRequirement { hint, .. } => hint.clone(),
            WorldErrorKind::TaskMismatch { world, .. } => format!("drop `--task` to use `{}`, or change the world's `task` line", world.name()),
            WorldErrorKind::NoTask => format!("add a line `task NAME` to the world or pass `--task`; the tasks are {}", task_list()),
        }
    }
}

fn task_list() -> String {
    Task::ALL
        .iter()
        .map(|t| format!("`{}`", t.name()))
        .collect::<Vec<_>>()
        .join(", ")
}

/// A problem in a world file: where, and what. Converts into a [`Diagnostic`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{kind}")]
pub struct WorldError {
    /// The primary location (a byte range of the world file).
    pub span: Span,
    pub kind: WorldErrorKind,
    /// A second location that explains the first (the first `hero` line of a duplicate, the first row of
    /// a ragged grid, the cell under the hero).
    pub related: Option<Span>,
}

impl WorldError {
    pub fn new(span: Span, kind: WorldErrorKind) -> WorldError {
        WorldError {
            span,
            kind,
            related: None,
        }
    }

    pub fn with_related(mut self, span: Span) -> WorldError {
        self.related = Some(span);
        self
    }

    pub fn code(&self) -> &'static str {
        self.kind.code()
    }
}

impl IntoDiagnostic for WorldError {
    fn into_diagnostic(self) -> Diagnostic {
        let mut d = Diagnostic::error(self.kind.code(), self.kind.to_string())
            .with_label(self.span, self.kind.label())
            .with_hint(self.kind.hint());
        if let Some(r) = self.related {
            let msg = match self.kind {
                WorldErrorKind::DuplicateDirective(_) => "first given here",
                WorldErrorKind::RaggedRow { .. } => "the first row",
                WorldErrorKind::HeroOnWall { .. } => "this cell is `#`",
                WorldErrorKind::TaskMismatch { .. } => "the requested task",
                _ => "related",
            };
            d = d.with_secondary(r, msg);
        }
        d
    }
}

/// The directives a world file knows.
const DIRECTIVES: [&str; 4] = ["task", "hero", "max_steps", "grid"];

struct Parser<'a> {
    text: &'a str,
    file: FileId,
}

impl<'a> Parser<'a> {
    fn span(&self, start: usize, end: usize) -> Span {
        Span::new(self.file, start, end)
    }

    fn word_span(&self, w: Word<'_>) -> Span {
        self.span(w.at, w.at + w.text.len())
    }

    fn err(&self, start: usize, end: usize, kind: WorldErrorKind) -> WorldError {
        WorldError::new(self.span(start, end), kind)
    }

    fn number(&self, w: Word<'_>, what: &'static str, max: u64) -> Result<u64, WorldError> {
        let bad = || {
            WorldError::new(
                self.word_span(w),
                WorldErrorKind::BadNumber {
                    what,
                    text: w.text.to_string(),
                },
            )
        };
        if w.text.is_empty() || !w.text.bytes().all(|b| b.is_ascii_digit()) {
            return Err(bad());
        }
        let n: u64 = w.text.parse().map_err(|_| bad())?;
        if n > max {
            return Err(WorldError::new(
                self.word_span(w),
                WorldErrorKind::TooLarge {
                    what,
                    found: n,
                    max,
                },
            ));
        }
        Ok(n)
    }

    fn expect_args(
        &self,
        words: &[Word<'_>],
        directive: &'static str,
        n: usize,
        expected: &'static str,
    ) -> Result<(), WorldError> {
        let found = words.len().saturating_sub(1);
        if found == n {
            return Ok(());
        }
        let (start, end) = match (words.first(), words.last()) {
            (Some(f), Some(l)) => (f.at, l.at + l.text.len()),
            _ => (0, 0),
        };
        Err(self.err(
            start,
            end,
            WorldErrorKind::WrongArgCount {
                directive,
                expected,
                found,
            },
        ))
    }

    fn parse(self) -> Result<(World, WorldSpans), WorldError> {
        let mut spans = WorldSpans::none(self.file);
        let mut task: Option<Task> = None;
        // (row, col, facing, span of the whole line, span of row and col words)
        let mut hero: Option<(u64, u64, Dir, Span, Span)> = None;
        let mut max_steps: Option<u64> = None;
        let mut grid_line: Option<Span> = None;
        let mut cols = 0usize;
        let mut rows = 0usize;
        let mut walls: Vec<bool> = Vec::new();
        let mut markers: Vec<u32> = Vec::new();

        for (at, line) in worldtext::lines(self.text) {
            if grid_line.is_none() {
                let words = worldtext::words(at, line);
                let Some(first) = words.first().copied() else {
                    continue;
                };
                let line_span = match words.last() {
                    Some(l) => self.span(first.at, l.at + l.text.len()),
                    None => self.word_span(first),
                };
                let dup = |prev: Option<Span>| -> Result<(), WorldError> {
                    match prev {
                        Some(p) => Err(WorldError::new(
                            self.word_span(first),
                            WorldErrorKind::DuplicateDirective(directive_name(first.text)),
                        )
                        .with_related(p)),
                        None => Ok(()),
                    }
                };
                match first.text {
                    "task" => {
                        dup(spans.task)?;
                        self.expect_args(&words, "task", 1, "a task name")?;
                        let name = words.get(1).copied().unwrap_or(first);
                        let t = Task::from_name(name.text).ok_or_else(|| {
                            WorldError::new(
                                self.word_span(name),
                                WorldErrorKind::UnknownTask {
                                    name: name.text.to_string(),
                                    suggestion: task_suggestion(name.text),
                                },
                            )
                        })?;
                        task = Some(t);
                        spans.task = Some(self.word_span(name));
                    }
                    "hero" => {
                        dup(spans.hero)?;
                        self.expect_args(&words, "hero", 3, "a row, a column and a facing")?;
                        let (Some(&r), Some(&c), Some(&f)) =
                            (words.get(1), words.get(2), words.get(3))
                        else {
                            continue;
                        };
                        let row = self.number(r, "row", u64::MAX)?;
                        let col = self.number(c, "column", u64::MAX)?;
                        let facing = Dir::from_name(f.text).ok_or_else(|| {
                            WorldError::new(
                                self.word_span(f),
                                WorldErrorKind::BadFacing(f.text.to_string()),
                            )
                        })?;
                        let rc = self.span(r.at, c.at + c.text.len());
                        hero = Some((row, col, facing, line_span, rc));
                        spans.hero = Some(line_span);
                    }
                    "max_steps" => {
                        dup(spans.max_steps)?;
                        self.expect_args(&words, "max_steps", 1, "a number")?;
                        let Some(&n) = words.get(1) else { continue };
                        max_steps = Some(self.number(n, "max_steps", MAX_STEPS_CAP)?);
                        spans.max_steps = Some(self.word_span(n));
                    }
                    "grid" => {
                        self.expect_args(&words, "grid", 0, "no arguments")?;
                        grid_line = Some(self.word_span(first));
                        spans.grid = self.word_span(first);
                    }
                    other => {
                        return Err(self.err(
                            first.at,
                            first.at + first.text.len(),
                            WorldErrorKind::UnknownDirective(other.to_string()),
                        ));
                    }
                }
                continue;
            }

            // A grid row.
            let trimmed = line.trim_start();
            if trimmed.is_empty() {
                continue;
            }
            let start = at + (line.len() - trimmed.len());
            let mut width = 0usize;
            for (i, ch) in trimmed.char_indices() {
                let cell = u8::try_from(ch).ok().and_then(cell_of);
                let Some((w, m)) = cell else {
                    return Err(self.err(
                        start + i,
                        start + i + ch.len_utf8(),
                        WorldErrorKind::BadCell(ch),
                    ));
                };
                walls.push(w);
                markers.push(m);
                width += 1;
            }
            if rows == 0 {
                if width > MAX_SIDE {
                    return Err(self.err(
                        start,
                        start + width,
                        WorldErrorKind::TooLarge {
                            what: "number of columns",
                            found: width as u64,
                            max: MAX_SIDE as u64,
                        },
                    ));
                }
                cols = width;
            } else if width != cols {
                let first_row = spans.row(0, cols);
                return Err(self
                    .err(
                        start,
                        start + width,
                        WorldErrorKind::RaggedRow {
                            row: rows,
                            expected: cols,
                            found: width,
                        },
                    )
                    .with_related(first_row));
            }
            if rows == MAX_SIDE {
                return Err(self.err(
                    start,
                    start + width,
                    WorldErrorKind::TooLarge {
                        what: "number of rows",
                        found: rows as u64 + 1,
                        max: MAX_SIDE as u64,
                    },
                ));
            }
            spans.row_starts.push(start);
            rows += 1;
        }

        let Some(grid_span) = grid_line else {
            let end = self.text.len();
            return Err(self.err(end, end, WorldErrorKind::MissingGrid));
        };
        if rows == 0 {
            return Err(WorldError::new(grid_span, WorldErrorKind::EmptyGrid));
        }
        let Some((hr, hc, facing, hero_span, rc_span)) = hero else {
            return Err(WorldError::new(grid_span, WorldErrorKind::MissingHero));
        };
        let (row, col) = match (usize::try_from(hr), usize::try_from(hc)) {
            (Ok(r), Ok(c)) if r < rows && c < cols => (r, c),
            _ => {
                return Err(WorldError::new(
                    rc_span,
                    WorldErrorKind::HeroOutside {
                        row: usize::try_from(hr).unwrap_or(usize::MAX),
                        col: usize::try_from(hc).unwrap_or(usize::MAX),
                        rows,
                        cols,
                    },
                ));
            }
        };
        let world = World {
            rows,
            cols,
            walls,
            markers,
            hero_row: row,
            hero_col: col,
            facing,
            task,
            max_steps,
        };
        if world.is_wall(row, col) {
            return Err(
                WorldError::new(hero_span, WorldErrorKind::HeroOnWall { row, col })
                    .with_related(spans.cell(row, col)),
            );
        }
        world.validate(&spans)?;
        Ok((world, spans))
    }
}

fn directive_name(word: &str) -> &'static str {
    DIRECTIVES
        .into_iter()
        .find(|d| *d == word)
        .unwrap_or("directive")
}

/// A likely intended task name: a near miss, or the artifact's name of a task.
fn task_suggestion(name: &str) -> Option<&'static str> {
    match name.to_ascii_lowercase().as_str() {
        "randommaze" => return Some("maze"),
        "doorkey" => return Some("doorKey"),
        _ => {}
    }
    did_you_mean(name, Task::ALL.iter().map(|t| t.name()))
}

/// The task a world is run with: `requested` (`--task`) if given, else the world's own `task` line.
/// They must agree when both are given.
pub fn resolve_task(
    world: &World,
    spans: &WorldSpans,
    requested: Option<Task>,
) -> Result<Task, WorldError> {
    match (world.task, requested) {
        (Some(w), Some(r)) if w != r => Err(WorldError::new(
            spans.task.unwrap_or(spans.grid),
            WorldErrorKind::TaskMismatch {
                world: w,
                requested: r,
            },
        )),
        (_, Some(r)) => Ok(r),
        (Some(w), None) => Ok(w),
        (None, None) => Err(WorldError::new(spans.grid, WorldErrorKind::NoTask)),
    }
}

#[cfg(test)]
#[path = "world_tests.rs"]
mod tests;
