//! The four cables of the plant at one position (docs/SPEC.md sections 13.1-13.3):
//! quasi-static and massless in the dynamics, each in its equilibrium for its end
//! points and unstrained length, warm-started from the previous evaluation.

use nalgebra::{Matrix2, Matrix3, Vector2, Vector3};

use crate::cable::{CableModel, CableSpan};
use crate::elastic::{
    complementary_energy, elastic_sag, solve_for_length_with_jacobian, CableMaterial, ElasticError, ElasticState,
};
use crate::error::InputError;
use crate::robot::Robot;
use crate::stiffness::{catenary_cable_stiffness, straight_chord_stiffness};

use super::PlantError;

/// Largest strain `T / EA` accepted: past it Hooke's law, and any real cable, have long
/// failed, and an unstrained length that needs it is "too short to reach".
pub const MAX_STRAIN: f64 = 1.0;

/// One cable at one position, before damping.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct CableAt {
    /// The elastic (quasi-static) force of the cable on P, N.
    pub force: Vector3<f64>,
    /// Unit chord `e = (B - P) / |B - P|`.
    pub chord: Vector3<f64>,
    /// `|B - P|`, m.
    pub distance: f64,
    /// Tension at P, N.
    pub tension_effector: f64,
    /// Tension at the pulley, N.
    pub tension_pulley: f64,
    /// Axial stiffness along the chord `e^T K_i e`, N/m (0 when not computed or slack).
    pub axial_stiffness: f64,
    /// Catenary: the cable's `(H, V_P)`; straight: unused.
    pub forces: [f64; 2],
    /// Straight cables: false when `|B - P| <= L0` (pulls nothing).
    pub taut: bool,
}

/// What a catenary carries to its next solve: its `(H, V_P)` and, when its flexibility
/// was computed, the first-order predictor `d(H, V_P) = F^-1 d(l, c)` from the span it
/// was solved at (one Newton iteration saved per solve).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub(super) struct Warm {
    forces: Option<[f64; 2]>,
    predictor: Option<(Matrix2<f64>, Vector2<f64>)>,
}

impl Warm {
    /// A warm start from known forces.
    pub fn from_forces(h: f64, v: f64) -> Self {
        Warm {
            forces: Some([h, v]),
            predictor: None,
        }
    }

    fn guess(&self, span: &CableSpan) -> Option<[f64; 2]> {
        let [h, v] = self.forces?;
        Some(match self.predictor {
            Some((inverse, at)) => {
                let step = inverse * (Vector2::new(span.horizontal, span.vertical) - at);
                [h + step[0], v + step[1]]
            }
            None => [h, v],
        })
    }
}

/// What the plant's cables are made of, and how to evaluate them.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) struct Cables {
    pub model: CableModel,
    pub material: CableMaterial,
    /// EA, N.
    pub stiffness: f64,
    pub pulleys: [[f64; 3]; 4],
    /// Smallest horizontal span of a catenary, m (P right under a pulley has none).
    pub min_horizontal: f64,
}

impl Cables {
    pub fn new(robot: &Robot, model: CableModel, stiffness: f64) -> Self {
        Cables {
            model,
            material: robot.cable_material(model),
            stiffness,
            pulleys: std::array::from_fn(|i| robot.pulley(i)),
            min_horizontal: 1e-9 * robot.size(),
        }
    }

    /// Cable `i` with unstrained length `l0` at `position`; `warm` is its `(H, V_P)`
    /// from the last evaluation (catenaries), updated. `axial` asks for the axial
    /// stiffness (the damping needs it).
    pub fn at(
        &self,
        i: usize,
        position: &Vector3<f64>,
        l0: f64,
        warm: &mut Warm,
        axial: bool,
    ) -> Result<CableAt, PlantError> {
        let offset = Vector3::from(self.pulleys[i]) - position;
        let distance = offset.norm();
        if distance.is_nan() || distance <= 0.0 {
            return Err(PlantError::Input(InputError::invalid(
                "plant.position",
                format!("the end-effector is at pulley {}", i + 1),
            )));
        }
        let chord = offset / distance;
        let cable = match self.model {
            CableModel::Straight => self.straight(chord, distance, l0),
            CableModel::Catenary => self.catenary(i, position, chord, distance, l0, warm, axial)?,
        };
        if cable.tension_effector.max(cable.tension_pulley) > MAX_STRAIN * self.stiffness {
            return Err(PlantError::Cable {
                cable: i + 1,
                message: format!(
                    "unstrained length {l0} m is too short to reach its pulley {distance} m away: \
                     the cable would need a strain T / EA above {MAX_STRAIN} (docs/SPEC.md section 13.1)"
                ),
            });
        }
        Ok(cable)
    }

    /// A straight elastic cable: `T = EA (|B - P| - L0) / L0` when stretched, else slack.
    fn straight(&self, chord: Vector3<f64>, distance: f64, l0: f64) -> CableAt {
        let taut = distance > l0;
        let tension = if taut {
            self.stiffness * (distance - l0) / l0
        } else {
            0.0
        };
        CableAt {
            force: chord * tension,
            chord,
            distance,
            tension_effector: tension,
            tension_pulley: tension,
            axial_stiffness: if taut { self.stiffness / l0 } else { 0.0 },
            forces: [0.0; 2],
            taut,
        }
    }

    /// An elastic catenary: `(H, V_P)` from Irvine's equations for its length
    /// ([`solve_for_length`], warm, then cold if the warm start fails); force
    /// `(H u, V_P)`; axial stiffness `(E^T e)^T F^-1 (E^T e)` (the lateral part of
    /// K_i is across the cable's plane, so e sees none of it).
    #[allow(clippy::too_many_arguments)]
    fn catenary(
        &self,
        i: usize,
        position: &Vector3<f64>,
        chord: Vector3<f64>,
        distance: f64,
        l0: f64,
        warm: &mut Warm,
        axial: bool,
    ) -> Result<CableAt, PlantError> {
        let span = self.span(i, position)?;
        let guess = warm.guess(&span);
        let solve = |guess| solve_for_length_with_jacobian(&self.material, &span, l0, guess, i);
        let solved = match solve(guess) {
            Err(_) if guess.is_some() => solve(None),
            result => result,
        };
        let (state, _, flexibility) = solved.map_err(|e| cable_error(i, e))?;
        let (h, v) = (state.horizontal_force, state.vertical_force_effector);
        *warm = Warm::from_forces(h, v);
        let vb = state.vertical_force_pulley(&self.material);
        let axial_stiffness = if axial {
            let spans = Vector2::new(span.horizontal, span.vertical);
            // Newton's last Jacobian: the flexibility to a relative 1e-9, which is all
            // the dashpot and the predictor need.
            let inverse = flexibility
                .try_inverse()
                .filter(|k| k.iter().all(|x| x.is_finite()))
                .ok_or_else(|| PlantError::Cable {
                    cable: i + 1,
                    message: "the catenary's flexibility is singular".into(),
                })?;
            warm.predictor = Some((inverse, spans));
            let along = spans / distance;
            along.dot(&(inverse * along))
        } else {
            0.0
        };
        let [ux, uy] = span.direction;
        Ok(CableAt {
            force: Vector3::new(h * ux, h * uy, v),
            chord,
            distance,
            tension_effector: h.hypot(v),
            tension_pulley: h.hypot(vb),
            axial_stiffness,
            forces: [h, v],
            taut: true,
        })
    }

    fn span(&self, i: usize, position: &Vector3<f64>) -> Result<CableSpan, PlantError> {
        CableSpan::between((*position).into(), self.pulleys[i], self.min_horizontal, i).map_err(|_| {
            PlantError::Input(InputError::invalid(
                "plant.position",
                format!(
                    "the end-effector is directly under pulley {}: a catenary needs a horizontal span",
                    i + 1
                ),
            ))
        })
    }

    fn elastic_state(&self, cable: &CableAt, l0: f64) -> ElasticState {
        ElasticState {
            horizontal_force: cable.forces[0],
            vertical_force_effector: cable.forces[1],
            unstrained_length: l0,
            stretch: 0.0,
        }
    }

    /// The cable's potential at P (docs/SPEC.md section 13.3), J: straight
    /// `EA (|B - P| - L0)^2 / (2 L0)` when taut, 0 when slack; catenary
    /// `U = H l + V_P c - Phi(H, V_P; L0) + w L0 z_B` (strain energy plus the cable's
    /// weight times the height of its centre of gravity; `grad_P U = -f`).
    pub fn potential(&self, i: usize, position: &Vector3<f64>, cable: &CableAt, l0: f64) -> Result<f64, PlantError> {
        match self.model {
            CableModel::Straight => Ok(0.5 * cable.tension_effector * (cable.distance - l0).max(0.0)),
            CableModel::Catenary => {
                let span = self.span(i, position)?;
                let [h, v] = cable.forces;
                let phi = complementary_energy(&self.material, h, v, l0);
                Ok(h * span.horizontal + v * span.vertical - phi + self.material.weight * l0 * self.pulleys[i][2])
            }
        }
    }

    /// The cable's stiffness K_i on P with its winch locked (docs/SPEC.md section 12.4).
    pub fn stiffness(
        &self,
        i: usize,
        position: &Vector3<f64>,
        cable: &CableAt,
        l0: f64,
    ) -> Result<Matrix3<f64>, PlantError> {
        Ok(match self.model {
            CableModel::Straight if !cable.taut => Matrix3::zeros(),
            CableModel::Straight => straight_chord_stiffness(
                &(cable.chord * cable.distance),
                cable.tension_effector,
                l0,
                self.stiffness,
            ),
            CableModel::Catenary => {
                catenary_cable_stiffness(&self.material, &self.span(i, position)?, &self.elastic_state(cable, l0))
            }
        })
    }

    /// The sag of the cable, m (0 for straight cables).
    pub fn sag(&self, i: usize, position: &Vector3<f64>, cable: &CableAt) -> Result<f64, PlantError> {
        Ok(match self.model {
            CableModel::Straight => 0.0,
            CableModel::Catenary => {
                let span = self.span(i, position)?;
                elastic_sag(&self.material, span.chord_slope(), cable.forces[0], cable.forces[1])
            }
        })
    }
}

fn cable_error(i: usize, error: ElasticError) -> PlantError {
    match error {
        ElasticError::Input(e) => PlantError::Input(e),
        ElasticError::NotConverged { iterations, .. } => PlantError::Cable {
            cable: i + 1,
            message: format!("the elastic catenary did not converge in {iterations} Newton iterations"),
        },
        ElasticError::TooShort { length, chord, .. } => PlantError::Cable {
            cable: i + 1,
            message: format!("unstrained length {length} m is shorter than the chord {chord} m"),
        },
        ElasticError::SingularJacobian { horizontal_force, .. } => PlantError::Cable {
            cable: i + 1,
            message: format!("the elastic catenary's Jacobian is singular at H = {horizontal_force} N"),
        },
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::robot::RobotSpec;

    /// The paper's robot's cables with axial stiffness `ea`.
    fn paper_cables(model: CableModel, ea: f64) -> Cables {
        let spec = RobotSpec {
            cable_stiffness: Some(ea),
            ..RobotSpec::default()
        };
        Cables::new(&Robot::new(spec).unwrap(), model, ea)
    }

    /// `grad_P U_i = -f_i` (the envelope theorem, docs/SPEC.md 13.3), by central
    /// differences with one Richardson step, for each cable, both models, slack or not.
    #[test]
    fn each_cable_force_is_minus_the_gradient_of_its_potential() {
        for model in CableModel::ALL {
            let cables = paper_cables(model, 1e6);
            for (p, lengths) in [
                ([40.0, 50.0, 10.0], [65.31, 79.21, 73.27, 58.0]),
                ([70.0, 20.0, 3.0], [76.0, 39.0, 81.0, 100.0]),
                ([20.0, 75.0, 18.0], [76.0, 85.9, 82.0, 30.0]),
            ] {
                let position = Vector3::from(p);
                for (i, &l0) in lengths.iter().enumerate() {
                    let potential = |q: Vector3<f64>| {
                        let cable = cables.at(i, &q, l0, &mut Warm::default(), false).unwrap();
                        cables.potential(i, &q, &cable, l0).unwrap()
                    };
                    let force = cables.at(i, &position, l0, &mut Warm::default(), false).unwrap().force;
                    for k in 0..3 {
                        let derivative = |h: f64| {
                            let mut step = Vector3::zeros();
                            step[k] = h;
                            (potential(position + step) - potential(position - step)) / (2.0 * h)
                        };
                        let h = 1e-3;
                        let gradient = (4.0 * derivative(h / 2.0) - derivative(h)) / 3.0;
                        let scale = force.norm().max(1.0);
                        assert!(
                            (gradient + force[k]).abs() < 1e-6 * scale,
                            "{model:?} cable {} at {p:?}, axis {k}: {gradient} vs {}",
                            i + 1,
                            -force[k]
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn the_axial_stiffness_is_the_chord_component_of_k() {
        for model in CableModel::ALL {
            let cables = paper_cables(model, 2e5);
            let position = Vector3::new(35.0, 40.0, 8.0);
            for (i, l0) in [60.0, 80.0, 85.0, 60.0].into_iter().enumerate() {
                let cable = cables.at(i, &position, l0, &mut Warm::default(), true).unwrap();
                let k = cables.stiffness(i, &position, &cable, l0).unwrap();
                let along = cable.chord.dot(&(k * cable.chord));
                // Newton's last Jacobian is the flexibility before a relative step of
                // at most 1e-9, so the two agree to about that.
                let relative = (along - cable.axial_stiffness).abs() / along.abs().max(1.0);
                assert!(relative < 1e-8, "{model:?} cable {}: {relative:e}", i + 1);
            }
        }
    }
}
