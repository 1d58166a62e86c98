//! `cablestab study paper`: the paper's study with its tables beside ours.

use std::path::{Path, PathBuf};

use cablestab::study::{paper_study, PaperStudy, StudyParameters, PAPER_EPSILON_MIN, PAPER_TABLE_3, PAPER_TABLE_4};

use crate::config::{to_json, write_file, RobotArgs, SpiralArgs};
use crate::plots::{self, Series};

#[derive(clap::Args)]
pub struct Args {
    /// Which study (only `paper`).
    #[arg(value_parser = ["paper"])]
    which: String,
    /// Robot file (the cable model is fixed by the study: both are run).
    #[arg(long, value_name = "robot.toml|json")]
    config: Option<PathBuf>,
    #[command(flatten)]
    spiral: SpiralArgs,
    /// Directory for CSVs and SVG figures.
    #[arg(long = "output", alias = "out", value_name = "DIR")]
    out: Option<PathBuf>,
    /// Print JSON (the whole study) instead of tables.
    #[arg(long)]
    json: bool,
}

pub fn run(args: Args) -> Result<(), String> {
    let robot = RobotArgs {
        config: args.config.clone(),
        model: cablestab::CableModel::Catenary,
        cable_stiffness: None,
        omega_min: None,
    }
    .robot()?;
    let parameters = StudyParameters {
        spiral: args.spiral.spiral(),
        duration: args.spiral.duration,
        samples: args.spiral.samples,
    };
    let study = paper_study(&robot, &parameters).map_err(|e| e.to_string())?;
    if let Some(dir) = &args.out {
        write_outputs(&study, dir)?;
    }
    if args.json {
        out!("{}", to_json(&study)?);
    } else {
        out_raw!("{}", tables(&study));
        if let Some(dir) = &args.out {
            out!("wrote CSVs and SVG figures to {}", dir.display());
        }
    }
    Ok(())
}

fn tables(study: &PaperStudy) -> String {
    let p = &study.parameters;
    let mut out = format!(
        "spiral R = {} m, w = {:.4} rad/s, a = {} m/s^2, {} s, {} samples; z_M = {:.3} m (straight), {:.3} m (catenary)\n\n",
        p.spiral.radius, p.spiral.angular_speed, p.spiral.acceleration, p.duration, p.samples, study.midline_top[0], study.midline_top[1]
    );
    out += "Table 3: tensions along the trajectory [N]   ours min .. max      paper min .. max\n";
    for (model, paper_min, paper_max) in PAPER_TABLE_3 {
        let ours = study.tensions.iter().find(|t| t.model == model).expect("both models");
        out += &format!(
            "  {:<10} {:>33.1} .. {:<9.1} {:>8.0} .. {:<6.0}\n",
            model.name(),
            ours.min,
            ours.max,
            paper_min,
            paper_max
        );
    }
    out += &format!(
        "\nmin eps = {:.4} ({:.1} %), paper: {:.0} %\n\n",
        study.epsilon_min,
        100.0 * study.epsilon_min,
        100.0 * PAPER_EPSILON_MIN
    );
    out += "Table 4: grey relational degrees (reference Omega_d,22)\n";
    out += "  factor   zeta 0.5 rank   zeta 0.6 rank   paper (0.5) rank\n";
    for (i, (name, paper_degree, paper_rank)) in PAPER_TABLE_4.iter().enumerate() {
        let [a, b] = [&study.sensitivity[0], &study.sensitivity[1]];
        out += &format!(
            "  {:<6} {:>10.4} {:>4} {:>11.4} {:>4} {:>13.4} {:>4}\n",
            name, a.degrees[i], a.ranks[i], b.degrees[i], b.ranks[i], paper_degree, paper_rank
        );
    }
    out
}

fn write_outputs(study: &PaperStudy, dir: &Path) -> Result<(), String> {
    let n = study.times.len();
    let mut stability = String::from("t,x,y,z,speed,omega_d_11,omega_d_12,omega_d_21,omega_d_22,eps\n");
    let mut tensions = String::from(
        "t,straight_T1,straight_T2,straight_T3,straight_T4,catenary_T1,catenary_T2,catenary_T3,catenary_T4\n",
    );
    for k in 0..n {
        let p = study.positions[k];
        stability += &format!(
            "{},{},{},{},{},{},{},{},{},{}\n",
            study.times[k],
            p[0],
            p[1],
            p[2],
            study.speeds[k],
            study.omega[0][k],
            study.omega[1][k],
            study.omega[2][k],
            study.omega[3][k],
            study.epsilon[k]
        );
        let [s, c] = [&study.tensions[0].series[k], &study.tensions[1].series[k]];
        tensions += &format!(
            "{},{},{},{},{},{},{},{},{}\n",
            study.times[k], s[0], s[1], s[2], s[3], c[0], c[1], c[2], c[3]
        );
    }
    write_file(dir, "stability.csv", &stability)?;
    write_file(dir, "tensions.csv", &tensions)?;
    let mut gra =
        String::from("factor,degree_zeta_0.5,rank_zeta_0.5,degree_zeta_0.6,rank_zeta_0.6,paper_degree,paper_rank\n");
    for (i, (name, paper_degree, paper_rank)) in PAPER_TABLE_4.iter().enumerate() {
        let [a, b] = [&study.sensitivity[0], &study.sensitivity[1]];
        gra += &format!(
            "{name},{},{},{},{},{paper_degree},{paper_rank}\n",
            a.degrees[i], a.ranks[i], b.degrees[i], b.ranks[i]
        );
    }
    write_file(dir, "gra.csv", &gra)?;

    let line = |k: usize| -> Vec<(f64, f64)> {
        study
            .times
            .iter()
            .copied()
            .zip(study.omega[k].iter().copied())
            .collect()
    };
    let series = |pairs: &[(usize, &'static str)]| -> Vec<Series<'static>> {
        pairs
            .iter()
            .map(|&(k, name)| Series { name, points: line(k) })
            .collect()
    };
    let t = "t [s]";
    plots::line_chart(
        &dir.join("fig4a.svg"),
        "Figure 4a: straight cables, without / with f(v)",
        t,
        "Omega_d",
        &series(&[(0, "s=1, t=1"), (1, "s=1, t=2")]),
    )?;
    plots::line_chart(
        &dir.join("fig4b.svg"),
        "Figure 4b: catenary cables, without / with f(v)",
        t,
        "Omega_d",
        &series(&[(2, "s=2, t=1"), (3, "s=2, t=2")]),
    )?;
    plots::line_chart(
        &dir.join("fig5a.svg"),
        "Figure 5a: with f(v), straight / catenary",
        t,
        "Omega_d",
        &series(&[(1, "s=1, t=2"), (3, "s=2, t=2")]),
    )?;
    plots::line_chart(
        &dir.join("fig5b.svg"),
        "Figure 5b: without f(v), straight / catenary",
        t,
        "Omega_s",
        &series(&[(0, "s=1, t=1"), (2, "s=2, t=1")]),
    )?;
    plots::line_chart(
        &dir.join("fig6a.svg"),
        "Figure 6a: Omega_d,11 and Omega_d,22",
        t,
        "Omega_d",
        &series(&[(0, "s=1, t=1"), (3, "s=2, t=2")]),
    )?;
    let eps = Series {
        name: "eps",
        points: study.times.iter().copied().zip(study.epsilon.iter().copied()).collect(),
    };
    plots::line_chart(
        &dir.join("fig6b.svg"),
        "Figure 6b: stability difference index eps",
        t,
        "eps",
        &[eps],
    )?;
    let names = ["T1", "T2", "T3", "T4"];
    for (m, file) in [(0, "tensions_straight.svg"), (1, "tensions_catenary.svg")] {
        let tensions = &study.tensions[m];
        let lines: Vec<Series> = (0..4)
            .map(|c| Series {
                name: names[c],
                points: study
                    .times
                    .iter()
                    .copied()
                    .zip(tensions.series.iter().map(|t| t[c]))
                    .collect(),
            })
            .collect();
        plots::line_chart(
            &dir.join(file),
            &format!("Tensions at the end-effector, {} cables", tensions.model.name()),
            t,
            "T [N]",
            &lines,
        )?;
    }
    let factors = study.sensitivity[0].factors.clone();
    let groups: Vec<(&str, Vec<f64>)> = vec![
        ("ours, zeta 0.5", study.sensitivity[0].degrees.clone()),
        ("ours, zeta 0.6", study.sensitivity[1].degrees.clone()),
        ("paper, zeta 0.5", PAPER_TABLE_4.iter().map(|r| r.1).collect()),
    ];
    plots::bar_chart(
        &dir.join("fig7.svg"),
        "Figure 7: grey relational degrees to Omega_d,22",
        &factors,
        &groups,
    )
}
