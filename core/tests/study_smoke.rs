use cablestab::study::{paper_study, StudyParameters};
use cablestab::Robot;

#[test]
fn paper_study_runs_with_the_defaults() {
    let study = paper_study(&Robot::default(), &StudyParameters::default()).unwrap();
    println!(
        "zM {:?} eps_min {} T {:?}",
        study.midline_top,
        study.epsilon_min,
        study.tensions.iter().map(|t| (t.min, t.max)).collect::<Vec<_>>()
    );
    for s in &study.sensitivity {
        println!("{} {:?} {:?}", s.zeta, s.degrees, s.ranks);
    }
    println!(
        "omega ends {:?}",
        study.omega.iter().map(|o| (o[0], o[o.len() - 1])).collect::<Vec<_>>()
    );
}
