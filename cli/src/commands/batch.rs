//! `cablestab batch`: a CSV of poses in, a CSV of pose records out, streamed.
//!
//! The input is read in blocks of [`BLOCK`] rows; each block goes through the core's
//! batch ([`cablestab::batch::map_chunks`]): chunks of [`CHUNK`] rows in parallel, each
//! a warm-started [`cablestab::batch::run_warm_each`] (the catenary optimum is unique,
//! so chunking changes results only at round-off level), and the chunks are written in
//! input order before the next block is read. Memory is bounded by the block, whatever
//! the file's size.
//!
//! The input columns are `t` and the core's pose columns
//! ([`cablestab::pose_columns::POSE_COLUMNS`]), the external force optional. The
//! output columns are the input columns, then the pose record of the core
//! ([`cablestab::record::COLUMNS`]), then `reason`. A cell whose quantity does not
//! exist ([`cablestab::record::defined`]: a tension where P is infeasible, the index
//! where it is undefined) is left empty. A row that cannot be evaluated (a value that
//! is not a number, a pose under a pulley) is kept as a row with its flags and its
//! reason, unless `--strict` asks to stop at the first one. The output is written
//! to a temporary file beside it and renamed at the end, so a failed run never leaves
//! half a file.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc;

use cablestab::batch::{self, run_warm_each};
use cablestab::pose_columns::{self, FORCE, MOTION};
use cablestab::record::{self, ColumnKind, Reason, COLUMNS};
use cablestab::speed_limit::{self, Motion, SpeedLimit};
use cablestab::{PoseEvaluator, PoseInput};

use crate::config::RobotArgs;

/// The time column, before the pose columns ([`MOTION`], then the optional [`FORCE`]).
const TIME: &str = "t";
/// Rows of one parallel chunk, one warm-started run: the core's, so that the batch and
/// Python's `evaluate` give the same bits.
const CHUNK: usize = cablestab::batch::CHUNK;
/// Rows of one block: 16 chunks keep the cores busy. About three blocks are alive at a
/// time (being read, solved, written), each about 13 MB of output text, which keeps the
/// whole run under 64 MB resident for any file size.
const BLOCK: usize = 16 * CHUNK;

#[derive(clap::Args)]
pub struct Args {
    #[command(flatten)]
    robot: RobotArgs,
    /// Input CSV with columns t,x,y,z,vx,vy,vz,ax,ay,az and optionally fex,fey,fez.
    #[arg(long)]
    input: PathBuf,
    /// Output CSV (must differ from the input).
    #[arg(long, alias = "out")]
    output: PathBuf,
    /// Stop at the first row that cannot be evaluated instead of writing it with its reason.
    #[arg(long)]
    strict: bool,
    /// Add the columns speed_limit (v*, m/s), speed_limit_binding (1 v_max, 2 margin, 3
    /// T_min, 4 T_max, 5 sag limit, 6 equilibrium, 7 midline point Q; 0 not computed) and
    /// speed_limit_cable (1..4, 0 none) before reason. Each row's path is its own motion:
    /// the direction of its velocity, the tangential part of its acceleration and the
    /// curvature its normal part gives (a_n / |v|^2); a row at rest has none (zeros).
    #[arg(long)]
    speed_limit: bool,
    /// Print a JSON summary instead of a table.
    #[arg(long)]
    json: bool,
}

/// Where each input column is: the time, then the pose columns.
struct Layout {
    required: Vec<usize>,
    force: Option<Vec<usize>>,
}

/// The required column names: the time, then [`MOTION`].
fn required_names() -> impl Iterator<Item = &'static str> {
    std::iter::once(TIME).chain(MOTION.iter().map(|c| c.name))
}

impl Layout {
    fn of(headers: &csv::StringRecord, name: &str) -> Result<Layout, String> {
        let index = |column: &str| headers.iter().position(|h| h == column);
        let need = || required_names().collect::<Vec<_>>().join(",");
        let required = required_names()
            .map(|column| index(column).ok_or_else(|| format!("{name}: missing column {column:?} (need {})", need())))
            .collect::<Result<Vec<_>, _>>()?;
        let optional: Vec<Option<usize>> = FORCE.iter().map(|c| index(c.name)).collect();
        let force = if optional.iter().all(Option::is_some) {
            Some(optional.into_iter().flatten().collect())
        } else if optional.iter().all(Option::is_none) {
            None
        } else {
            return Err(format!(
                "{name}: give all of {} or none",
                pose_columns::names(FORCE, ",")
            ));
        };
        Ok(Layout { required, force })
    }

    fn header(&self, speed_limit: bool) -> String {
        let mut names: Vec<&str> = required_names().collect();
        if self.force.is_some() {
            names.extend(FORCE.iter().map(|c| c.name));
        }
        names.extend(COLUMNS.iter().map(|c| c.name));
        if speed_limit {
            names.extend(speed_limit::COLUMNS.iter().map(|c| c.0));
        }
        names.push("reason");
        names.join(",")
    }
}

/// One input row: its line number, and its pose or why it has none.
struct Row {
    line: usize,
    parsed: Result<(f64, PoseInput), String>,
    /// The input fields as written, echoed when they could not be read.
    raw: Vec<String>,
}

impl Row {
    /// The pose of a row that was read.
    fn pose(&self) -> Option<&PoseInput> {
        self.parsed.as_ref().ok().map(|(_, pose)| pose)
    }
}

fn parse_row(record: &csv::StringRecord, layout: &Layout, line: usize) -> Row {
    let field = |column: usize, label: &str| -> Result<f64, String> {
        let text = record.get(column).unwrap_or("");
        match text.parse::<f64>() {
            Ok(value) if value.is_finite() => Ok(value),
            Ok(_) => Err(format!("line {line}, column {label}: must be finite, got {text}")),
            Err(_) => Err(format!("line {line}, column {label}: {text:?} is not a number")),
        }
    };
    let parsed = (|| {
        // The time, then the pose columns in the order of the core's table.
        let columns = layout.required.iter().chain(layout.force.iter().flatten());
        let labels = required_names().chain(FORCE.iter().map(|c| c.name));
        let mut v = [0.0; 1 + pose_columns::POSE_COLUMNS.len()];
        let mut given = 0;
        for ((slot, &column), label) in v.iter_mut().zip(columns).zip(labels) {
            *slot = field(column, label)?;
            given += 1;
        }
        Ok((v[0], pose_columns::pose_of(&v[1..given])))
    })();
    let raw = match &parsed {
        Ok(_) => Vec::new(),
        Err(_) => {
            let mut columns: Vec<usize> = layout.required.clone();
            columns.extend(layout.force.iter().flatten());
            columns
                .iter()
                .map(|&c| record.get(c).unwrap_or("").to_string())
                .collect()
        }
    };
    Row { line, parsed, raw }
}

/// What a chunk found.
#[derive(Default)]
struct Tally {
    rows: usize,
    infeasible: usize,
    unstable: usize,
    unevaluated: usize,
}

impl Tally {
    /// Counts a row: its record, or `None` for a row that could not be read.
    fn count(&mut self, row: Option<&batch::Row>) {
        self.rows += 1;
        match row {
            Some(row) if !matches!(row.reason, Some(Reason::Unevaluated(_))) => {
                let flag = |name: &str| record::index_of(name).is_some_and(|i| row.values[i] == 1.0);
                let feasible = flag("feasible");
                self.infeasible += usize::from(!feasible);
                self.unstable += usize::from(feasible && !flag("stable"));
            }
            _ => self.unevaluated += 1,
        }
    }

    fn add(&mut self, other: &Tally) {
        self.rows += other.rows;
        self.infeasible += other.infeasible;
        self.unstable += other.unstable;
        self.unevaluated += other.unevaluated;
    }
}

/// Appends `,value` in the shortest round-trip form (ryu) for reals, as an integer for
/// flags and counts.
fn push_value(line: &mut String, kind: ColumnKind, value: f64) {
    line.push(',');
    match kind {
        ColumnKind::Real => line.push_str(ryu::Buffer::new().format(value)),
        ColumnKind::Flag | ColumnKind::Count => line.push_str(itoa::Buffer::new().format(value as u64)),
    }
}

/// Appends a text field, quoted as CSV wants when it holds a comma, quote or newline.
fn push_text(line: &mut String, text: &str) {
    if text.contains([',', '"', '\n', '\r']) {
        line.push('"');
        line.push_str(&text.replace('"', "\"\""));
        line.push('"');
    } else {
        line.push_str(text);
    }
}

/// Solves and formats one chunk: the core's warm-started run of its rows.
fn run_chunk(
    context: &PoseEvaluator,
    rows: &[Row],
    has_force: bool,
    options: &Args,
    name: &str,
) -> Result<(String, Tally), String> {
    let mut text = String::with_capacity(rows.len() * 640);
    let mut tally = Tally::default();
    run_warm_each(context, rows, Row::pose, |i, result| {
        let row = &rows[i];
        if options.strict {
            match (&result, &row.parsed) {
                (
                    Some(batch::Row {
                        reason: Some(Reason::Unevaluated(error)),
                        ..
                    }),
                    _,
                ) => return Err(format!("{name}: line {}: {error}", row.line)),
                (None, Err(message)) => return Err(format!("{name}: {message}")),
                _ => {}
            }
        }
        push_inputs(&mut text, row, has_force);
        let (values, defined, why) = match (&result, &row.parsed) {
            (Some(r), _) => (r.values, r.defined, r.reason.as_ref().map(|r| r.to_string())),
            (None, parsed) => (
                record::UNEVALUATED,
                record::defined(None),
                parsed.as_ref().err().map(|message| format!("not read: {message}")),
            ),
        };
        for ((column, value), defined) in COLUMNS.iter().zip(values).zip(defined) {
            if defined {
                push_value(&mut text, column.kind, value);
            } else {
                text.push(',');
            }
        }
        let why = match (&row.parsed, options.speed_limit) {
            (Ok((_, pose)), true) => {
                let limit = speed_limit_of(context, pose);
                let values = limit.as_ref().map_or([0.0; 3], SpeedLimit::values);
                for (kind, value) in [ColumnKind::Real, ColumnKind::Count, ColumnKind::Count]
                    .into_iter()
                    .zip(values)
                {
                    push_value(&mut text, kind, value);
                }
                why.or_else(|| limit.err().map(|e| format!("speed limit not computed: {e}")))
            }
            (Err(_), true) => {
                text.push_str(",0,0,0");
                why
            }
            (_, false) => why,
        };
        text.push(',');
        if let Some(why) = why {
            push_text(&mut text, &why);
        }
        text.push('\n');
        tally.count(result.as_ref());
        Ok(())
    })?;
    Ok((text, tally))
}

/// The speed limit along the row's own path ([`Motion::of_pose`]).
fn speed_limit_of(context: &PoseEvaluator, pose: &PoseInput) -> Result<SpeedLimit, String> {
    let motion = Motion::of_pose(pose).map_err(|e| e.to_string())?;
    SpeedLimit::at(context, pose.position, &motion).map_err(|e| e.to_string())
}

/// The input columns of a row: its numbers, or its fields as written when unread.
fn push_inputs(text: &mut String, row: &Row, has_force: bool) {
    match &row.parsed {
        Ok((time, p)) => {
            text.push_str(ryu::Buffer::new().format(*time));
            let given = if has_force {
                pose_columns::POSE_COLUMNS.len()
            } else {
                MOTION.len()
            };
            for value in &pose_columns::values_of(p)[..given] {
                push_value(text, ColumnKind::Real, *value);
            }
        }
        Err(_) => {
            for (i, field) in row.raw.iter().enumerate() {
                if i > 0 {
                    text.push(',');
                }
                push_text(text, field);
            }
        }
    }
}

/// Refuses an output that is the input file itself (it would be truncated first).
fn check_distinct(input: &Path, output: &Path) -> Result<(), String> {
    let same = match (input.canonicalize(), output.canonicalize()) {
        (Ok(a), Ok(b)) => a == b,
        _ => false,
    };
    if same {
        return Err(format!(
            "--output {}: is the input file; write the results to another file",
            output.display()
        ));
    }
    Ok(())
}

pub fn run(args: Args) -> Result<(), String> {
    check_distinct(&args.input, &args.output)?;
    let context = PoseEvaluator::new(args.robot.robot()?, args.robot.model).map_err(|e| e.to_string())?;
    let name = args.input.display().to_string();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .flexible(true)
        .from_path(&args.input)
        .map_err(|e| format!("{name}: {e}"))?;
    let headers = reader.headers().map_err(|e| format!("{name}: {e}"))?.clone();
    let layout = Layout::of(&headers, &name)?;

    let temporary = temporary_path(&args.output);
    let failed = |e: std::io::Error| format!("{}: {e}", args.output.display());
    let mut out = BufWriter::new(File::create(&temporary).map_err(failed)?);
    let result = stream(&context, &mut reader, &layout, &mut out, &args, &name);
    let result = result.and_then(|tally| {
        out.flush().map_err(failed)?;
        drop(out);
        std::fs::rename(&temporary, &args.output).map_err(failed)?;
        Ok(tally)
    });
    let tally = match result {
        Ok(tally) => tally,
        Err(message) => {
            let _ = std::fs::remove_file(&temporary);
            return Err(message);
        }
    };
    summarise(&args, &context, &tally);
    Ok(())
}

/// Reads, solves and writes block after block, in three stages that overlap: a reader
/// thread parses the next block while the chunks of this one are solved on all cores
/// and a writer thread writes the previous one. Bounded channels keep at most a few
/// blocks in memory. Returns the totals.
fn stream(
    context: &PoseEvaluator,
    reader: &mut csv::Reader<File>,
    layout: &Layout,
    out: &mut (impl Write + Send),
    args: &Args,
    name: &str,
) -> Result<Tally, String> {
    let failed = |e: std::io::Error| format!("{}: {e}", args.output.display());
    writeln!(out, "{}", layout.header(args.speed_limit)).map_err(failed)?;
    let (blocks, read) = mpsc::sync_channel::<Result<Vec<Row>, String>>(1);
    let (texts, solved) = mpsc::sync_channel::<Vec<(String, Tally)>>(1);
    std::thread::scope(|scope| {
        scope.spawn(move || read_blocks(reader, layout, name, &blocks));
        let writer = scope.spawn(move || -> Result<Tally, String> {
            let mut total = Tally::default();
            for chunks in solved {
                for (text, tally) in &chunks {
                    out.write_all(text.as_bytes()).map_err(failed)?;
                    total.add(tally);
                }
            }
            Ok(total)
        });
        for block in read {
            let chunks = batch::map_chunks(&block?, |rows| {
                run_chunk(context, rows, layout.force.is_some(), args, name)
            })
            .into_iter()
            .collect::<Result<Vec<_>, String>>()?;
            if texts.send(chunks).is_err() {
                break; // the writer failed: its error is returned below
            }
        }
        drop(texts);
        let total = writer.join().map_err(|_| "the writer thread failed".to_string())??;
        if total.rows == 0 {
            return Err(format!("{name}: no data rows"));
        }
        Ok(total)
    })
}

/// Parses the input into blocks of [`BLOCK`] rows and sends them in order; stops at a
/// malformed CSV record (sent as an error) or when the receiver is gone.
fn read_blocks(
    reader: &mut csv::Reader<File>,
    layout: &Layout,
    name: &str,
    blocks: &mpsc::SyncSender<Result<Vec<Row>, String>>,
) {
    let mut records = reader.records();
    let mut line = 1;
    loop {
        let mut block = Vec::with_capacity(BLOCK);
        for record in records.by_ref().take(BLOCK) {
            line += 1;
            match record {
                Ok(record) => block.push(parse_row(&record, layout, line)),
                Err(e) => {
                    let _ = blocks.send(Err(format!("{name}: line {line}: {e}")));
                    return;
                }
            }
        }
        if block.is_empty() || blocks.send(Ok(block)).is_err() {
            return;
        }
    }
}

/// `results.csv` -> `results.csv.partial` in the same directory (so the rename is atomic).
fn temporary_path(output: &Path) -> PathBuf {
    let mut name = output.file_name().map(|n| n.to_os_string()).unwrap_or_default();
    name.push(".partial");
    output.with_file_name(name)
}

fn summarise(args: &Args, context: &PoseEvaluator, tally: &Tally) {
    if args.json {
        out!(
            "{}",
            serde_json::json!({"rows": tally.rows, "infeasible": tally.infeasible, "unstable": tally.unstable,
                "not_evaluated": tally.unevaluated, "output": args.output, "model": context.model(),
                "midline_top": context.midline_top()})
        );
    } else {
        out!(
            "{} poses ({} cables), {} infeasible, {} unstable, {} not evaluated, written to {}",
            tally.rows,
            context.model().name(),
            tally.infeasible,
            tally.unstable,
            tally.unevaluated,
            args.output.display()
        );
    }
}
