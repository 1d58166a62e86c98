//! The lean records of many poses: only the columns asked for, each in its own type
//! (float64, bool, int64), and the reasons as codes into a table of distinct texts.
//!
//! The poses are read straight from the caller's array, one chunk of
//! [`cablestab::batch::CHUNK`] rows at a time, and each chunk is a
//! [`cablestab::batch::run_warm`], so the values are the bits of `cablestab batch`.
//! Chunk boundaries fall on multiples of `CHUNK` counted from `first_row`, the number of
//! the first row in the whole table: a table evaluated in pieces gives the bits of the
//! table evaluated at once.

use std::collections::HashMap;

use cablestab::batch::{run_warm, CHUNK};
use cablestab::record::{ColumnKind, COLUMNS};
use cablestab::{PoseEvaluator, PoseInput};
use numpy::ndarray::ArrayView2;

/// The values of one column, in its type.
pub enum Values {
    /// float64.
    Real(Vec<f64>),
    /// bool.
    Flag(Vec<bool>),
    /// int64.
    Count(Vec<i64>),
}

/// A mutable piece of one column (the rows of one chunk).
enum Piece<'a> {
    Real(&'a mut [f64]),
    Flag(&'a mut [bool]),
    Count(&'a mut [i64]),
}

/// The selected columns and the reasons of every pose.
pub struct Lean {
    /// `(index into COLUMNS, values)`, in the order asked for.
    pub columns: Vec<(usize, Values)>,
    /// Per pose, the index of its reason in `reasons` (0 = "": nothing zeroed or
    /// clamped), when the reasons were asked for.
    pub codes: Option<Vec<i32>>,
    /// The distinct reasons, "" first, in order of first appearance.
    pub reasons: Vec<String>,
}

/// The result did not fit in memory.
#[derive(Debug)]
pub struct OutOfMemory;

/// A zeroed vector of `n` values, or [`OutOfMemory`] (never Rust's abort).
fn zeros<T: Clone + Default>(n: usize) -> Result<Vec<T>, OutOfMemory> {
    let mut values = Vec::new();
    values.try_reserve_exact(n).map_err(|_| OutOfMemory)?;
    values.resize(n, T::default());
    Ok(values)
}

/// Bytes of the result of `rows` poses with `columns` and, if asked, the reason codes.
pub fn result_bytes(rows: usize, columns: &[usize], reasons: bool) -> usize {
    let per_row: usize = columns
        .iter()
        .map(|&c| match COLUMNS[c].kind {
            ColumnKind::Flag => 1,
            ColumnKind::Real | ColumnKind::Count => 8,
        })
        .sum::<usize>()
        + if reasons { 4 } else { 0 };
    rows.saturating_mul(per_row)
}

/// Allocates the result; fails (instead of aborting) when it does not fit.
fn allocate(rows: usize, columns: &[usize], reasons: bool) -> Result<Lean, OutOfMemory> {
    let mut out = Vec::with_capacity(columns.len());
    for &c in columns {
        let values = match COLUMNS[c].kind {
            ColumnKind::Real => Values::Real(zeros(rows)?),
            ColumnKind::Flag => Values::Flag(zeros(rows)?),
            ColumnKind::Count => Values::Count(zeros(rows)?),
        };
        out.push((c, values));
    }
    let codes = if reasons { Some(zeros(rows)?) } else { None };
    Ok(Lean {
        columns: out,
        codes,
        reasons: vec![String::new()],
    })
}

/// The lengths of the chunks of `rows` rows whose first row is row `first_row` of the
/// whole table: boundaries on multiples of [`CHUNK`].
fn chunk_lengths(first_row: usize, rows: usize) -> Vec<usize> {
    let mut lengths = Vec::with_capacity(rows / CHUNK + 2);
    let mut done = 0;
    while done < rows {
        let to_boundary = CHUNK - (first_row + done) % CHUNK;
        let length = to_boundary.min(rows - done);
        lengths.push(length);
        done += length;
    }
    lengths
}

/// Splits every column (and the codes) into pieces of `lengths`, one job per chunk.
fn split<'a>(lean: &'a mut Lean, lengths: &[usize]) -> Vec<(Vec<Piece<'a>>, Option<&'a mut [i32]>)> {
    let mut rests: Vec<Piece<'a>> = lean
        .columns
        .iter_mut()
        .map(|(_, v)| match v {
            Values::Real(v) => Piece::Real(v.as_mut_slice()),
            Values::Flag(v) => Piece::Flag(v.as_mut_slice()),
            Values::Count(v) => Piece::Count(v.as_mut_slice()),
        })
        .collect();
    let mut codes_rest = lean.codes.as_deref_mut();
    let mut jobs = Vec::with_capacity(lengths.len());
    for &n in lengths {
        let mut pieces = Vec::with_capacity(rests.len());
        for rest in rests.iter_mut() {
            let piece = match std::mem::replace(rest, Piece::Real(&mut [])) {
                Piece::Real(s) => {
                    let (head, tail) = s.split_at_mut(n);
                    *rest = Piece::Real(tail);
                    Piece::Real(head)
                }
                Piece::Flag(s) => {
                    let (head, tail) = s.split_at_mut(n);
                    *rest = Piece::Flag(tail);
                    Piece::Flag(head)
                }
                Piece::Count(s) => {
                    let (head, tail) = s.split_at_mut(n);
                    *rest = Piece::Count(tail);
                    Piece::Count(head)
                }
            };
            pieces.push(piece);
        }
        let codes = codes_rest.take().map(|s| {
            let (head, tail) = s.split_at_mut(n);
            codes_rest = Some(tail);
            head
        });
        jobs.push((pieces, codes));
    }
    jobs
}

/// Row `i` of an (N, 9) or (N, 12) array as a pose: its columns are the core's
/// pose columns, in order (no external force for 9 columns).
pub fn pose_at(view: &ArrayView2<'_, f64>, i: usize) -> PoseInput {
    let mut values = [0.0; 12];
    for (k, value) in values.iter_mut().enumerate().take(view.ncols()) {
        *value = view[[i, k]];
    }
    cablestab::pose_columns::pose_of(&values)
}

/// One chunk: its rows `start..start + n` of `view`, warm-started along themselves,
/// into its pieces; returns the chunk's own table of reasons (its codes index it).
fn run_chunk(
    context: &PoseEvaluator,
    view: &ArrayView2<'_, f64>,
    (start, n): (usize, usize),
    columns: &[usize],
    (mut pieces, mut codes): (Vec<Piece<'_>>, Option<&mut [i32]>),
) -> Vec<String> {
    let poses: Vec<PoseInput> = (start..start + n).map(|i| pose_at(view, i)).collect();
    let mut table: Vec<String> = vec![String::new()];
    let mut seen: HashMap<String, i32> = HashMap::new();
    run_warm(context, &poses, |i, values, why| {
        for (piece, &c) in pieces.iter_mut().zip(columns) {
            let value = values[c];
            match piece {
                Piece::Real(s) => s[i] = value,
                Piece::Flag(s) => s[i] = value != 0.0,
                Piece::Count(s) => s[i] = value as i64,
            }
        }
        if let Some(codes) = codes.as_deref_mut() {
            codes[i] = match why {
                None => 0,
                Some(text) => *seen.entry(text).or_insert_with_key(|text| {
                    table.push(text.clone());
                    (table.len() - 1) as i32
                }),
            };
        }
    });
    table
}

/// The records of every row of `view` (finite, checked by the caller), only `columns`
/// (indices into [`COLUMNS`]) and the reasons if `reasons`; chunks run in parallel on
/// rayon's current pool.
pub fn evaluate(
    context: &PoseEvaluator,
    view: &ArrayView2<'_, f64>,
    first_row: usize,
    columns: &[usize],
    reasons: bool,
) -> Result<Lean, OutOfMemory> {
    use rayon::prelude::*;
    let rows = view.nrows();
    let mut lean = allocate(rows, columns, reasons)?;
    let lengths = chunk_lengths(first_row, rows);
    let starts: Vec<usize> = lengths
        .iter()
        .scan(0, |at, &n| {
            let start = *at;
            *at += n;
            Some(start)
        })
        .collect();
    let jobs = split(&mut lean, &lengths);
    let tables: Vec<Vec<String>> = jobs
        .into_par_iter()
        .zip(starts.par_iter().zip(lengths.par_iter()))
        .map(|(job, (&start, &n))| run_chunk(context, view, (start, n), columns, job))
        .collect();
    if reasons {
        merge_reasons(&mut lean, &lengths, tables);
    }
    Ok(lean)
}

/// One table of distinct reasons for the whole result, and every chunk's codes
/// renumbered into it.
fn merge_reasons(lean: &mut Lean, lengths: &[usize], tables: Vec<Vec<String>>) {
    let mut global: HashMap<String, i32> = HashMap::new();
    let Some(codes) = lean.codes.as_mut() else { return };
    let mut at = 0;
    for (table, &n) in tables.into_iter().zip(lengths) {
        let renumber: Vec<i32> = table
            .into_iter()
            .map(|text| {
                if text.is_empty() {
                    return 0;
                }
                *global.entry(text).or_insert_with_key(|text| {
                    lean.reasons.push(text.clone());
                    (lean.reasons.len() - 1) as i32
                })
            })
            .collect();
        for code in &mut codes[at..at + n] {
            *code = renumber[*code as usize];
        }
        at += n;
    }
}
