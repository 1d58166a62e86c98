//! The return status and the call-sequence state of an instance, as bits so that each
//! function's allowed states are one mask.

/// Return status, with the numbering FMI 2.0 and FMI 3.0 share.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
#[repr(i32)]
pub enum Status {
    /// All well.
    Ok = 0,
    /// Computation continues; something was logged.
    Warning = 1,
    /// This call could not be carried out; it may be retried.
    Discard = 2,
    /// The instance is in the error state until reset.
    Error = 3,
    /// The instance cannot be used any more.
    Fatal = 4,
}

/// The call-sequence state: the union of the FMI 2.0 and FMI 3.0 state machines,
/// as bits so that each function's allowed states are one mask.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[repr(u32)]
pub enum State {
    /// After instantiation.
    Instantiated = 1,
    /// Between enter and exit initialisation mode.
    InitializationMode = 2,
    /// Model Exchange event mode.
    EventMode = 4,
    /// Model Exchange continuous-time mode.
    ContinuousTimeMode = 8,
    /// Co-Simulation, ready for a step (FMI 2 stepComplete, FMI 3 Step Mode).
    StepMode = 16,
    /// Co-Simulation step discarded (FMI 2 stepFailed).
    StepFailed = 32,
    /// After terminate.
    Terminated = 64,
    /// After an Error status: only reset, free, getters and FMU state restore.
    Error = 128,
    /// After a Fatal status: only free.
    Fatal = 256,
}

impl State {
    /// Every state, in bit order.
    pub const ALL: [State; 9] = [
        State::Instantiated,
        State::InitializationMode,
        State::EventMode,
        State::ContinuousTimeMode,
        State::StepMode,
        State::StepFailed,
        State::Terminated,
        State::Error,
        State::Fatal,
    ];

    /// The bit of this state in an allowed-state mask.
    pub fn bit(self) -> u32 {
        self as u32
    }

    /// The state whose bit is `bit` (reading a serialised FMU state).
    pub fn from_bit(bit: u32) -> Option<State> {
        State::ALL.into_iter().find(|s| s.bit() == bit)
    }

    /// Whether the parameters are still settable (before `ExitInitializationMode`).
    pub fn before_initialization_end(self) -> bool {
        matches!(self, State::Instantiated | State::InitializationMode)
    }

    /// Whether an instance of `interface` can be in this state (a Model Exchange
    /// instance never steps; a Co-Simulation one has no event or continuous-time mode).
    pub(super) fn belongs_to(self, interface: Interface) -> bool {
        match self {
            State::EventMode | State::ContinuousTimeMode => interface == Interface::ModelExchange,
            State::StepMode | State::StepFailed => interface == Interface::CoSimulation,
            _ => true,
        }
    }
}

/// Model Exchange or Co-Simulation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// Model Exchange: the importer sets the time and reads the outputs.
    ModelExchange,
    /// Co-Simulation: the unit advances in `doStep`.
    CoSimulation,
}
