//! MiniGrid world files (`.world` with `--env minigrid`): the [`World`] value (the grid of
//! [`Cell`]s, the agent, what it carries), its parser and printer, and the diagnostics a malformed
//! file produces.
//!
//! ```text
//! // comments start with //
//! task doorKey8x8          // optional: which task's reward applies (else --task)
//! agent 3 1 east           // row col facing; rows count from the top (row 0 = north border)
//! carrying key yellow      // optional: what the agent holds (a key, ball or box and its colour)
//! max_steps 120            // optional: overrides the task's fuel
//! grid
//! ################
//! ##......##....##
//! ##..Ky..Ly....##
//! ...
//! ```
//!
//! Every cell is two characters: `##` wall, `..` empty, `GG` goal, `~~` lava, and for the coloured
//! objects a capital letter and a colour: `D` closed door, `L` locked door, `O` open door, `K` key,
//! `A` ball, `B` box; colours `r` red, `g` green, `b` blue, `p` purple, `y` yellow, `e` grey
//! (`Ly` is a locked yellow door). The agent stands on an empty, goal or open-door cell; the outer
//! border is wall.
//!
//! Error codes are those of Karel world files where the problem is the same (`E0401`-`E0418`; the
//! `hero` of Karel is the `agent` here), plus `E0419` for a bad `carrying` line.

use super::task::Task;
use crate::diag::{did_you_mean, Diagnostic, IntoDiagnostic};
use crate::domains::geom::Dir;
use crate::span::{FileId, Span};
use crate::worldtext::{self, Word};

/// The largest number of rows or columns a world may have.
pub const MAX_SIDE: usize = 256;
/// The largest `max_steps` a world file may set.
pub const MAX_STEPS_CAP: u64 = 1_000_000_000;

/// What occupies a cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Kind {
    Empty,
    Wall,
    Goal,
    Lava,
    /// A closed door that opens with `toggle`.
    ClosedDoor,
    /// A closed door that opens with `toggle` only while the agent carries a key of its colour.
    LockedDoor,
    OpenDoor,
    Key,
    Ball,
    Box,
}

impl Kind {
    /// Whether the object can be carried.
    pub fn is_item(self) -> bool {
        matches!(self, Kind::Key | Kind::Ball | Kind::Box)
    }
    /// Whether the agent can stand on it.
    pub fn walkable(self) -> bool {
        matches!(self, Kind::Empty | Kind::Goal | Kind::OpenDoor | Kind::Lava)
    }
    pub fn name(self) -> &'static str {
        match self {
            Kind::Empty => "empty",
            Kind::Wall => "wall",
            Kind::Goal => "goal",
            Kind::Lava => "lava",
            Kind::ClosedDoor => "closed door",
            Kind::LockedDoor => "locked door",
            Kind::OpenDoor => "open door",
            Kind::Key => "key",
            Kind::Ball => "ball",
            Kind::Box => "box",
        }
    }
}

/// MiniGrid's six colours.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Colour {
    Red,
    Green,
    Blue,
    Purple,
    Yellow,
    Grey,
}

impl Colour {
    pub const ALL: [Colour; 6] = [
        Colour::Red,
        Colour::Green,
        Colour::Blue,
        Colour::Purple,
        Colour::Yellow,
        Colour::Grey,
    ];
    pub fn name(self) -> &'static str {
        match self {
            Colour::Red => "red",
            Colour::Green => "green",
            Colour::Blue => "blue",
            Colour::Purple => "purple",
            Colour::Yellow => "yellow",
            Colour::Grey => "grey",
        }
    }
    pub fn from_name(name: &str) -> Option<Colour> {
        Colour::ALL.into_iter().find(|c| c.name() == name)
    }
    /// The letter of the grid notation.
    pub fn letter(self) -> char {
        match self {
            Colour::Red => 'r',
            Colour::Green => 'g',
            Colour::Blue => 'b',
            Colour::Purple => 'p',
            Colour::Yellow => 'y',
            Colour::Grey => 'e',
        }
    }
    fn from_letter(c: u8) -> Option<Colour> {
        Colour::ALL.into_iter().find(|x| x.letter() as u8 == c)
    }
    /// The colour as an SVG fill.
    pub fn rgb(self) -> &'static str {
        match self {
            Colour::Red => "#e03c3c",
            Colour::Green => "#3cb44b",
            Colour::Blue => "#3c6ee0",
            Colour::Purple => "#9b4fd0",
            Colour::Yellow => "#e0c020",
            Colour::Grey => "#8c8c8c",
        }
    }
}

/// One cell: what is there, and its colour (grey for the colourless kinds).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Cell {
    pub kind: Kind,
    pub colour: Colour,
}

impl Cell {
    pub const EMPTY: Cell = Cell::plain(Kind::Empty);
    pub const WALL: Cell = Cell::plain(Kind::Wall);
    pub const GOAL: Cell = Cell::plain(Kind::Goal);
    pub const LAVA: Cell = Cell::plain(Kind::Lava);

    pub const fn plain(kind: Kind) -> Cell {
        Cell {
            kind,
            colour: Colour::Grey,
        }
    }
    pub const fn new(kind: Kind, colour: Colour) -> Cell {
        Cell { kind, colour }
    }

    /// The two characters of the grid notation.
    pub fn code(self) -> [char; 2] {
        let letter = match self.kind {
            Kind::Empty => return ['.', '.'],
            Kind::Wall => return ['#', '#'],
            Kind::Goal => return ['G', 'G'],
            Kind::Lava => return ['~', '~'],
            Kind::ClosedDoor => 'D',
            Kind::LockedDoor => 'L',
            Kind::OpenDoor => 'O',
            Kind::Key => 'K',
            Kind::Ball => 'A',
            Kind::Box => 'B',
        };
        [letter, self.colour.letter()]
    }

    /// Parses the two characters of the grid notation.
    pub fn from_code(a: u8, b: u8) -> Option<Cell> {
        let plain = match (a, b) {
            (b'.', b'.') => Some(Kind::Empty),
            (b'#', b'#') => Some(Kind::Wall),
            (b'G', b'G') => Some(Kind::Goal),
            (b'~', b'~') => Some(Kind::Lava),
            _ => None,
        };
        if let Some(k) = plain {
            return Some(Cell::plain(k));
        }
        let kind = match a {
            b'D' => Kind::ClosedDoor,
            b'L' => Kind::LockedDoor,
            b'O' => Kind::OpenDoor,
            b'K' => Kind::Key,
            b'A' => Kind::Ball,
            b'B' => Kind::Box,
            _ => return None,
        };
        Some(Cell::new(kind, Colour::from_letter(b)?))
    }
}

/// One MiniGrid state: the grid, the agent (position and facing), what it carries, and the optional
/// `task` and `max_steps` of a world file.
///
/// The grid is row-major; the agent is always inside the grid (constructors and setters keep that),
/// but a hand-built world may put it on a wall or leave the border open: [`World::validate`] reports
/// that, and the domain treats everything outside the grid as wall.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct World {
    rows: usize,
    cols: usize,
    pub(crate) cells: Vec<Cell>,
    /// The agent's cell index (`row * cols + col`).
    pub(crate) agent: usize,
    pub(crate) facing: Dir,
    pub(crate) carrying: Option<Cell>,
    /// The task whose reward applies (`task` line), if the world names one.
    pub task: Option<Task>,
    /// Overrides the task's fuel (`max_steps` line).
    pub max_steps: Option<u64>,
}

impl World {
    /// A room of `rows × cols` cells (each clamped to `3..=MAX_SIDE`) with a wall border, the agent at
    /// (1, 1) facing east, carrying nothing.
    pub fn new(rows: usize, cols: usize) -> World {
        let rows = rows.clamp(3, MAX_SIDE);
        let cols = cols.clamp(3, MAX_SIDE);
        let mut cells = vec![Cell::EMPTY; rows * cols];
        for r in 0..rows {
            for c in 0..cols {
                if r == 0 || c == 0 || r + 1 == rows || c + 1 == cols {
                    cells[r * cols + c] = Cell::WALL;
                }
            }
        }
        World {
            rows,
            cols,
            cells,
            agent: cols + 1,
            facing: Dir::East,
            carrying: None,
            task: None,
            max_steps: None,
        }
    }

    /// A world from rows in the grid notation (two characters per cell); `None` if they are empty,
    /// ragged, too large or hold a bad cell. The agent is at (1, 1) facing east.
    pub fn from_rows(rows: &[&str]) -> Option<World> {
        let width = rows.first()?.len();
        if width == 0 || width % 2 == 1 || width / 2 > MAX_SIDE || rows.len() > MAX_SIDE {
            return None;
        }
        let cols = width / 2;
        let mut cells = Vec::with_capacity(rows.len() * cols);
        for row in rows {
            let b = row.as_bytes();
            if b.len() != width {
                return None;
            }
            for pair in b.chunks_exact(2) {
                cells.push(Cell::from_code(pair[0], pair[1])?);
            }
        }
        let mut w = World {
            rows: rows.len(),
            cols,
            cells,
            agent: 0,
            facing: Dir::East,
            carrying: None,
            task: None,
            max_steps: None,
        };
        w.set_agent(1, 1, Dir::East);
        Some(w)
    }

    pub fn rows(&self) -> usize {
        self.rows
    }

    pub fn cols(&self) -> usize {
        self.cols
    }

    pub(crate) fn index(&self, row: usize, col: usize) -> Option<usize> {
        (row < self.rows && col < self.cols).then(|| row * self.cols + col)
    }

    /// The cell at `(row, col)`; wall outside the grid.
    pub fn get(&self, row: usize, col: usize) -> Cell {
        self.index(row, col)
            .and_then(|i| self.cells.get(i).copied())
            .unwrap_or(Cell::WALL)
    }

    /// Set a cell; `false` (and nothing changes) outside the grid.
    pub fn set(&mut self, row: usize, col: usize, cell: Cell) -> bool {
        match self.index(row, col).and_then(|i| self.cells.get_mut(i)) {
            Some(c) => {
                *c = cell;
                true
            }
            None => false,
        }
    }

    /// `(row, col, facing)` of the agent.
    pub fn agent(&self) -> (usize, usize, Dir) {
        let c = self.cols.max(1);
        (self.agent / c, self.agent % c, self.facing)
    }

    /// Place the agent; `false` (and nothing changes) outside the grid.
    pub fn set_agent(&mut self, row: usize, col: usize, facing: Dir) -> bool {
        match self.index(row, col) {
            Some(i) => {
                self.agent = i;
                self.facing = facing;
                true
            }
            None => false,
        }
    }

    /// What the agent carries (a key, ball or box).
    pub fn carrying(&self) -> Option<Cell> {
        self.carrying
    }

    /// Set what the agent carries; only items are accepted (`false` otherwise).
    pub fn set_carrying(&mut self, item: Option<Cell>) -> bool {
        if item.is_some_and(|c| !c.kind.is_item()) {
            return false;
        }
        self.carrying = item;
        true
    }

    /// Every `(row, col)` in row-major order.
    pub fn cells(&self) -> impl Iterator<Item = (usize, usize)> + '_ {
        (0..self.rows).flat_map(move |r| (0..self.cols).map(move |c| (r, c)))
    }

    /// The cells holding `kind`, in row-major order.
    pub fn find(&self, kind: Kind) -> Vec<(usize, usize)> {
        self.cells()
            .filter(|&(r, c)| self.get(r, c).kind == kind)
            .collect()
    }

    /// The world file for this state; `parse(to_text(w)) == w`.
    pub fn to_text(&self) -> String {
        let mut out = String::with_capacity((self.cols * 2 + 1) * self.rows + 96);
        if let Some(t) = self.task {
            out.push_str(&format!("task {}\n", t.name()));
        }
        let (r, c, f) = self.agent();
        out.push_str(&format!("agent {r} {c} {f}\n"));
        if let Some(item) = self.carrying {
            out.push_str(&format!(
                "carrying {} {}\n",
                item.kind.name(),
                item.colour.name()
            ));
        }
        if let Some(m) = self.max_steps {
            out.push_str(&format!("max_steps {m}\n"));
        }
        out.push_str("grid\n");
        for r in 0..self.rows {
            for c in 0..self.cols {
                out.extend(self.get(r, c).code());
            }
            out.push('\n');
        }
        out
    }

    /// Parses a world file. `file` is the id the returned error's span points into.
    pub fn parse(text: &str, file: FileId) -> Result<World, WorldError> {
        World::parse_spanned(text, file).map(|(w, _)| w)
    }

    /// Parses a world file and also returns where its parts are, for later diagnostics.
    pub fn parse_spanned(text: &str, file: FileId) -> Result<(World, WorldSpans), WorldError> {
        Parser { text, file }.parse()
    }

    /// The checks that do not depend on a task: the agent stands on a cell it can stand on, and the
    /// outer border is wall. (`parse` makes them too.)
    pub fn validate(&self, spans: &WorldSpans) -> Result<(), WorldError> {
        let (r, c, _) = self.agent();
        let under = self.get(r, c);
        if !under.kind.walkable() || under.kind == Kind::Lava {
            return Err(WorldError::new(
                spans.agent.unwrap_or(spans.grid),
                WorldErrorKind::AgentBlocked {
                    row: r,
                    col: c,
                    what: under.kind.name(),
                },
            )
            .with_related(spans.cell(r, c)));
        }
        for (r, c) in self.cells() {
            let border = r == 0 || c == 0 || r + 1 == self.rows || c + 1 == self.cols;
            if border && self.get(r, c).kind != Kind::Wall {
                return Err(WorldError::new(
                    spans.cell(r, c),
                    WorldErrorKind::OpenBorder { row: r, col: c },
                ));
            }
        }
        Ok(())
    }
}

/// Where the parts of a parsed world file are (byte offsets), for diagnostics found after parsing.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct WorldSpans {
    pub file: FileId,
    pub task: Option<Span>,
    pub agent: Option<Span>,
    pub max_steps: Option<Span>,
    /// The line `grid`.
    pub grid: Span,
    /// The byte offset of each grid row's first cell.
    pub row_starts: Vec<usize>,
}

impl WorldSpans {
    /// Spans for a world that was not read from a file.
    pub fn none(file: FileId) -> WorldSpans {
        WorldSpans {
            file,
            ..WorldSpans::default()
        }
    }

    /// The span of one grid cell (its two characters; the grid line if it is not in the file).
    pub fn cell(&self, row: usize, col: usize) -> Span {
        match self.row_starts.get(row) {
            Some(&s) => Span::new(self.file, s + 2 * col, s + 2 * col + 2),
            None => self.grid,
        }
    }
}

/// What is wrong with a MiniGrid world file (or with a world for its task).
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
    BadCell(String),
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
    #[error("the world has no agent")]
    MissingAgent,
    #[error("the agent at ({row}, {col}) is outside the {rows}×{cols} grid")]
    AgentOutside {
        row: usize,
        col: usize,
        rows: usize,
        cols: usize,
    },
    #[error("the agent at ({row}, {col}) stands on a {what}")]
    AgentBlocked {
        row: usize,
        col: usize,
        what: &'static str,
    },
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
    #[error("the agent cannot carry `{0}`")]
    BadCarrying(String),
}

impl WorldErrorKind {
    /// The stable diagnostic code of this kind.
    pub fn code(&self) -> &'static str {
        use WorldErrorKind::*;
        match self {
            UnknownDirective(_) => "E0401",
            DuplicateDirective(_) => "E0402",
            WrongArgCount { .. } => "E0403",
            BadNumber { .. } => "E0404",
            BadFacing(_) => "E0405",
            UnknownTask { .. } => "E0406",
            MissingGrid => "E0407",
            EmptyGrid => "E0408",
            BadCell(_) => "E0409",
            RaggedRow { .. } => "E0410",
            TooLarge { .. } => "E0411",
            MissingAgent => "E0412",
            AgentOutside { .. } => "E0413",
            AgentBlocked { .. } => "E0414",
            OpenBorder { .. } => "E0415",
            TaskRequirement { .. } => "E0416",
            TaskMismatch { .. } => "E0417",
            NoTask => "E0418",
            BadCarrying(_) => "E0419",
        }
    }

    fn label(&self) -> String {
        use WorldErrorKind::*;
        match self {
            UnknownDirective(_) => "not a directive".into(),
            DuplicateDirective(_) => "given again here".into(),
            WrongArgCount { expected, .. } => format!("expected {expected}"),
            BadNumber { what, .. } => format!("expected a {what}"),
            BadFacing(_) => "expected north, east, south or west".into(),
            UnknownTask { .. } => "not a MiniGrid task".into(),
            MissingGrid => "the file ends without a line `grid`".into(),
            EmptyGrid => "no rows follow".into(),
            BadCell(_) => "unknown cell".into(),
            RaggedRow { found, .. } => format!("this row has {found} cells"),
            TooLarge { .. } => "too large".into(),
            MissingAgent => "the grid starts here, but no `agent` line came before it".into(),
            AgentOutside { .. } => "outside the grid".into(),
            AgentBlocked { .. } => "the agent is placed here".into(),
            OpenBorder { .. } => "a border cell that is not `##`".into(),
            TaskRequirement { .. } => "here".into(),
            TaskMismatch { .. } => "the world's task".into(),
            NoTask => "this world names no task".into(),
            BadCarrying(_) => "not a key, ball or box".into(),
        }
    }

    fn hint(&self) -> String {
        use WorldErrorKind::*;
        match self {
            UnknownDirective(_) => "the directives are `task`, `agent`, `carrying`, `max_steps` and `grid`; grid rows come after the line `grid`".into(),
            DuplicateDirective(d) => format!("keep one `{d}` line"),
            WrongArgCount { directive, .. } => match *directive {
                "agent" => "write `agent ROW COL FACING`, e.g. `agent 1 1 east`".into(),
                "task" => "write `task NAME`, e.g. `task doorKey8x8`".into(),
                "max_steps" => "write `max_steps N`, e.g. `max_steps 150`".into(),
                "carrying" => "write `carrying KIND COLOUR`, e.g. `carrying key yellow`".into(),
                _ => "write `grid` alone on its line; the rows follow on the next lines".into(),
            },
            BadNumber { .. } => "write a non-negative whole number in decimal digits".into(),
            BadFacing(_) => "the facing is one of `north`, `east`, `south`, `west`".into(),
            UnknownTask { suggestion, .. } => match suggestion {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("the MiniGrid tasks are {}", task_list()),
            },
            MissingGrid => "add a line `grid` followed by the rows, two characters per cell".into(),
            EmptyGrid => "write the rows after `grid`, top to bottom, two characters per cell: `##` wall, `..` empty, `GG` goal, `~~` lava, `Ky` a yellow key".into(),
            BadCell(_) => "a cell is two characters: `##` wall, `..` empty, `GG` goal, `~~` lava, or `D` closed door, `L` locked door, `O` open door, `K` key, `A` ball, `B` box followed by a colour `r`, `g`, `b`, `p`, `y` or `e` (grey)".into(),
            RaggedRow { .. } => "every row of the grid must have the same number of cells".into(),
            TooLarge { .. } => format!("a world has at most {MAX_SIDE} rows and columns and a budget of at most {MAX_STEPS_CAP} steps"),
            MissingAgent => "add a line such as `agent 1 1 east` before `grid`".into(),
            AgentOutside { rows, cols, .. } => format!("rows count from 0 to {} and columns from 0 to {}, from the top left", rows.saturating_sub(1), cols.saturating_sub(1)),
            AgentBlocked { .. } => "place the agent on an empty (`..`), goal (`GG`) or open-door cell".into(),
            OpenBorder { .. } => "the outer border of a MiniGrid world is wall: make the first and last row and column `##`".into(),
            TaskRequirement { hint, .. } => hint.clone(),
            TaskMismatch { world, .. } => format!("drop `--task` to use `{}`, or change the world's `task` line", world.name()),
            NoTask => format!("add a line `task NAME` to the world or pass `--task`; the tasks are {}", task_list()),
            BadCarrying(_) => "write `carrying key COLOUR`, `carrying ball COLOUR` or `carrying box COLOUR`".into(),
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

/// A problem in a MiniGrid world file: where, and what. Converts into a [`Diagnostic`].
#[derive(Clone, Debug, PartialEq, Eq, thiserror::Error)]
#[error("{kind}")]
pub struct WorldError {
    pub span: Span,
    pub kind: WorldErrorKind,
    /// A second location that explains the first.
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
                WorldErrorKind::AgentBlocked { .. } => "this cell",
                WorldErrorKind::TaskMismatch { .. } => "the requested task",
                _ => "related",
            };
            d = d.with_secondary(r, msg);
        }
        d
    }
}

const DIRECTIVES: [&str; 5] = ["task", "agent", "carrying", "max_steps", "grid"];

struct Parser<'a> {
    text: &'a str,
    file: FileId,
}

type Agent = (u64, u64, Dir, Span, Span);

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
        let mut agent: Option<Agent> = None;
        let mut carrying: Option<(Cell, Span)> = None;
        let mut carrying_span: Option<Span> = None;
        let mut max_steps: Option<u64> = None;
        let mut grid_line: Option<Span> = None;
        let mut cols = 0usize;
        let mut cells: Vec<Cell> = Vec::new();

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
                                    suggestion: did_you_mean(
                                        name.text,
                                        Task::ALL.iter().map(|t| t.name()),
                                    ),
                                },
                            )
                        })?;
                        task = Some(t);
                        spans.task = Some(self.word_span(name));
                    }
                    "agent" => {
                        dup(spans.agent)?;
                        self.expect_args(&words, "agent", 3, "a row, a column and a facing")?;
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
                        agent = Some((row, col, facing, line_span, rc));
                        spans.agent = Some(line_span);
                    }
                    "carrying" => {
                        dup(carrying_span)?;
                        self.expect_args(&words, "carrying", 2, "a kind and a colour")?;
                        let (Some(&k), Some(&c)) = (words.get(1), words.get(2)) else {
                            continue;
                        };
                        let kind = match k.text {
                            "key" => Kind::Key,
                            "ball" => Kind::Ball,
                            "box" => Kind::Box,
                            other => {
                                return Err(WorldError::new(
                                    self.word_span(k),
                                    WorldErrorKind::BadCarrying(other.to_string()),
                                ))
                            }
                        };
                        let colour = Colour::from_name(c.text).ok_or_else(|| {
                            WorldError::new(
                                self.word_span(c),
                                WorldErrorKind::BadCarrying(format!("{} {}", k.text, c.text)),
                            )
                        })?;
                        carrying = Some((Cell::new(kind, colour), line_span));
                        carrying_span = Some(line_span);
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
            let bytes = trimmed.as_bytes();
            let mut width = 0usize;
            let mut i = 0usize;
            while i < bytes.len() {
                let a = bytes[i];
                let b = bytes.get(i + 1).copied();
                let cell = b.and_then(|b| Cell::from_code(a, b));
                let Some(cell) = cell else {
                    // The bad cell's text: its two characters (one at the end of a row), whole UTF-8.
                    let end = trimmed
                        .char_indices()
                        .map(|(j, ch)| j + ch.len_utf8())
                        .find(|&e| e >= (i + 2).min(bytes.len()))
                        .unwrap_or(bytes.len());
                    let text = trimmed.get(i..end).unwrap_or("?").to_string();
                    return Err(self.err(start + i, start + end, WorldErrorKind::BadCell(text)));
                };
                cells.push(cell);
                width += 1;
                i += 2;
            }
            let rows = spans.row_starts.len();
            if rows == 0 {
                if width > MAX_SIDE {
                    return Err(self.err(
                        start,
                        start + bytes.len(),
                        WorldErrorKind::TooLarge {
                            what: "number of columns",
                            found: width as u64,
                            max: MAX_SIDE as u64,
                        },
                    ));
                }
                cols = width;
            } else if width != cols {
                let first = spans.row_starts.first().copied().unwrap_or(0);
                return Err(self
                    .err(
                        start,
                        start + bytes.len(),
                        WorldErrorKind::RaggedRow {
                            row: rows,
                            expected: cols,
                            found: width,
                        },
                    )
                    .with_related(self.span(first, first + 2 * cols)));
            }
            if rows == MAX_SIDE {
                return Err(self.err(
                    start,
                    start + bytes.len(),
                    WorldErrorKind::TooLarge {
                        what: "number of rows",
                        found: rows as u64 + 1,
                        max: MAX_SIDE as u64,
                    },
                ));
            }
            spans.row_starts.push(start);
        }

        let Some(grid_span) = grid_line else {
            let end = self.text.len();
            return Err(self.err(end, end, WorldErrorKind::MissingGrid));
        };
        let rows = spans.row_starts.len();
        if rows == 0 {
            return Err(WorldError::new(grid_span, WorldErrorKind::EmptyGrid));
        }
        let Some((ar, ac, facing, _, rc_span)) = agent else {
            return Err(WorldError::new(grid_span, WorldErrorKind::MissingAgent));
        };
        let (row, col) = match (usize::try_from(ar), usize::try_from(ac)) {
            (Ok(r), Ok(c)) if r < rows && c < cols => (r, c),
            _ => {
                return Err(WorldError::new(
                    rc_span,
                    WorldErrorKind::AgentOutside {
                        row: usize::try_from(ar).unwrap_or(usize::MAX),
                        col: usize::try_from(ac).unwrap_or(usize::MAX),
                        rows,
                        cols,
                    },
                ));
            }
        };
        let world = World {
            rows,
            cols,
            cells,
            agent: row * cols + col,
            facing,
            carrying: carrying.map(|(c, _)| c),
            task,
            max_steps,
        };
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
