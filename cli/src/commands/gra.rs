//! `cablestab gra`: grey relational analysis of a CSV file (docs/SPEC.md section 6).

use std::path::PathBuf;

use cablestab::gra::{self, Criterion, Extremes, GraOptions, GraResult, Normalisation};
use clap::ValueEnum;

use crate::config::to_json;

#[derive(Clone, Copy, ValueEnum)]
enum Mode {
    /// First column the reference, the others comparisons; rows are samples.
    Sequences,
    /// Rows are alternatives, columns criteria.
    Decision,
}

#[derive(Clone, Copy, ValueEnum)]
enum NormaliseArg {
    /// (x - min) / (max - min) of each sequence (docs/SPEC.md 6).
    MinMax,
    /// x / x(1): divided by the sequence's first value.
    Initial,
    /// x / mean of the sequence.
    Mean,
}

#[derive(Clone, Copy, ValueEnum)]
enum ExtremesArg {
    /// min and max of |x0 - xi| over all comparisons and samples (Deng's choice).
    Global,
    /// min and max of |x0 - xi| over each comparison's own samples.
    PerSequence,
}

#[derive(clap::Args)]
pub struct Args {
    /// CSV with a header row of names, then one row per sample or alternative.
    #[arg(long)]
    input: PathBuf,
    /// What the rows and columns are.
    #[arg(long, value_enum, default_value = "sequences")]
    mode: Mode,
    /// How each sequence is made dimensionless before it is compared.
    #[arg(long, visible_alias = "normalize", value_enum, default_value = "min-max")]
    normalise: NormaliseArg,
    /// Distinguishing coefficient zeta in (0, 1].
    #[arg(long, default_value_t = 0.5)]
    zeta: f64,
    /// Where the min and max distances of the grey relational coefficient are taken.
    #[arg(long, value_enum, default_value = "global")]
    extremes: ExtremesArg,
    /// Decision mode: one of max|min per criterion, comma separated.
    #[arg(long, value_delimiter = ',')]
    criteria: Vec<String>,
    /// Weights: per sample (sequences) or per criterion (decision), comma separated.
    #[arg(long, value_delimiter = ',', allow_negative_numbers = true)]
    weights: Option<Vec<f64>>,
    /// Print JSON instead of a table.
    #[arg(long)]
    json: bool,
}

/// Reads a numeric CSV: header names and columns.
fn read_columns(path: &PathBuf) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let name = path.display();
    let mut reader = csv::ReaderBuilder::new()
        .trim(csv::Trim::All)
        .from_path(path)
        .map_err(|e| format!("{name}: {e}"))?;
    let headers: Vec<String> = reader
        .headers()
        .map_err(|e| format!("{name}: {e}"))?
        .iter()
        .map(String::from)
        .collect();
    if !headers.is_empty() && headers.iter().all(|h| h.parse::<f64>().is_ok()) {
        return Err(format!(
            "{name}: line 1 ({}) holds numbers, not column names: add a first row that names the columns",
            headers.join(",")
        ));
    }
    let mut columns = vec![Vec::new(); headers.len()];
    for (number, record) in reader.records().enumerate() {
        let line = number + 2;
        let record = record.map_err(|e| format!("{name}: line {line}: {e}"))?;
        for (column, text) in record.iter().enumerate() {
            let value: f64 = text.parse().map_err(|_| {
                format!(
                    "{name}: line {line}, column {}: {text:?} is not a number",
                    headers[column]
                )
            })?;
            if !value.is_finite() {
                return Err(format!(
                    "{name}: line {line}, column {}: must be finite, got {text}",
                    headers[column]
                ));
            }
            columns[column].push(value);
        }
    }
    if columns.first().is_none_or(|c| c.is_empty()) {
        return Err(format!("{name}: no data rows"));
    }
    Ok((headers, columns))
}

pub fn run(args: Args) -> Result<(), String> {
    let (headers, columns) = read_columns(&args.input)?;
    let options = GraOptions {
        zeta: args.zeta,
        normalisation: match args.normalise {
            NormaliseArg::MinMax => Normalisation::MinMax,
            NormaliseArg::Initial => Normalisation::Initial,
            NormaliseArg::Mean => Normalisation::Mean,
        },
        extremes: match args.extremes {
            ExtremesArg::Global => Extremes::Global,
            ExtremesArg::PerSequence => Extremes::PerSequence,
        },
        weights: args.weights.clone(),
    };
    let (names, result): (Vec<String>, GraResult) = match args.mode {
        Mode::Sequences => {
            if columns.len() < 2 {
                return Err(format!(
                    "{}: need a reference column and at least one comparison",
                    args.input.display()
                ));
            }
            let result = gra::sequences(&columns[0], &columns[1..], &options).map_err(|e| e.to_string())?;
            (headers[1..].to_vec(), result)
        }
        Mode::Decision => {
            let criteria: Vec<Criterion> = if args.criteria.is_empty() {
                vec![Criterion::LargerBetter; columns.len()]
            } else {
                args.criteria
                    .iter()
                    .map(|c| match c.trim() {
                        "max" => Ok(Criterion::LargerBetter),
                        "min" => Ok(Criterion::SmallerBetter),
                        other => Err(format!("criteria: expected max or min, got {other:?}")),
                    })
                    .collect::<Result<_, _>>()?
            };
            if criteria.len() != columns.len() {
                return Err(format!(
                    "criteria: {} given for {} columns",
                    criteria.len(),
                    columns.len()
                ));
            }
            let rows = columns[0].len();
            let alternatives: Vec<Vec<f64>> = (0..rows).map(|i| columns.iter().map(|c| c[i]).collect()).collect();
            let result = gra::decision_matrix(&alternatives, &criteria, &options).map_err(|e| e.to_string())?;
            ((1..=rows).map(|i| format!("alternative {i}")).collect(), result)
        }
    };
    if args.json {
        let items: Vec<_> = names
            .iter()
            .zip(&result.degrees)
            .zip(&result.ranks)
            .map(|((name, degree), rank)| serde_json::json!({"name": name, "degree": degree, "rank": rank}))
            .collect();
        out!("{}", to_json(&serde_json::json!({"zeta": args.zeta, "items": items}))?);
    } else {
        out!("{:<20} {:>10} {:>5}", "item", "degree", "rank");
        for ((name, degree), rank) in names.iter().zip(&result.degrees).zip(&result.ranks) {
            out!("{name:<20} {degree:>10.6} {rank:>5}");
        }
    }
    Ok(())
}
