//! The Co-Simulation state machine of FMI 2.0 (section 4.2.4) as far as this
//! layer can reach it, and which variables may be set in which state.
//!
//! Reachable states: `Instantiated` → (`fmi2EnterInitializationMode`)
//! `InitializationMode` → (`fmi2ExitInitializationMode`) `StepComplete` ⇄
//! (`fmi2DoStep` returning Discard) `StepFailed` → (`fmi2Terminate`)
//! `Terminated`; any state → `Error` when the model fails or panics;
//! `fmi2Reset` returns to `Instantiated`, `fmi2SetFMUstate` to the state the
//! snapshot was taken in. `stepInProgress`/`stepCanceled` (asynchronous
//! steps) and `fatal` are never entered: steps are synchronous, and a failing
//! or panicking model only affects its own instance (fmi2Error, not
//! fmi2Fatal, per the definitions in section 2.1.3).

use serde::{Deserialize, Serialize};

use crate::variables::{Causality, Initial, VarType, Variability, Variable};

/// State of one instance.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub(crate) enum Phase {
    Instantiated,
    InitializationMode,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

impl Phase {
    pub(crate) const fn name(self) -> &'static str {
        match self {
            Self::Instantiated => "instantiated",
            Self::InitializationMode => "initializationMode",
            Self::StepComplete => "stepComplete",
            Self::StepFailed => "stepFailed",
            Self::Terminated => "terminated",
            Self::Error => "error",
        }
    }
}

/// The `fmi2GetXxxStatus` family.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum StatusQuery {
    Status,
    Real,
    Integer,
    Boolean,
    String,
}

/// An FMI function that takes a component, for messages and state checks.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Call {
    SetDebugLogging,
    SetupExperiment,
    EnterInitializationMode,
    ExitInitializationMode,
    Terminate,
    Reset,
    Get(VarType),
    Set(VarType),
    GetFmuState,
    SetFmuState,
    FreeFmuState,
    SerializedFmuStateSize,
    SerializeFmuState,
    DeSerializeFmuState,
    DoStep,
    GetStatus(StatusQuery),
    Unsupported(Unsupported),
}

/// Optional functions this layer declares as not provided; they always fail
/// with a message saying which capability flag rules them out.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Unsupported {
    GetDirectionalDerivative,
    SetRealInputDerivatives,
    GetRealOutputDerivatives,
    CancelStep,
}

impl Unsupported {
    pub(crate) const fn reason(self) -> &'static str {
        match self {
            Self::GetDirectionalDerivative => {
                "not provided (providesDirectionalDerivative=\"false\")"
            }
            Self::SetRealInputDerivatives => "not provided (canInterpolateInputs=\"false\")",
            Self::GetRealOutputDerivatives => "not provided (maxOutputDerivativeOrder=\"0\")",
            Self::CancelStep => {
                "no asynchronous step can be in progress (canRunAsynchronuously=\"false\")"
            }
        }
    }
}

impl Call {
    /// The C function name.
    pub(crate) const fn name(self) -> &'static str {
        match self {
            Self::SetDebugLogging => "fmi2SetDebugLogging",
            Self::SetupExperiment => "fmi2SetupExperiment",
            Self::EnterInitializationMode => "fmi2EnterInitializationMode",
            Self::ExitInitializationMode => "fmi2ExitInitializationMode",
            Self::Terminate => "fmi2Terminate",
            Self::Reset => "fmi2Reset",
            Self::Get(VarType::Real) => "fmi2GetReal",
            Self::Get(VarType::Integer) => "fmi2GetInteger",
            Self::Get(VarType::Boolean) => "fmi2GetBoolean",
            Self::Get(VarType::String) => "fmi2GetString",
            Self::Set(VarType::Real) => "fmi2SetReal",
            Self::Set(VarType::Integer) => "fmi2SetInteger",
            Self::Set(VarType::Boolean) => "fmi2SetBoolean",
            Self::Set(VarType::String) => "fmi2SetString",
            Self::GetFmuState => "fmi2GetFMUstate",
            Self::SetFmuState => "fmi2SetFMUstate",
            Self::FreeFmuState => "fmi2FreeFMUstate",
            Self::SerializedFmuStateSize => "fmi2SerializedFMUstateSize",
            Self::SerializeFmuState => "fmi2SerializeFMUstate",
            Self::DeSerializeFmuState => "fmi2DeSerializeFMUstate",
            Self::DoStep => "fmi2DoStep",
            Self::Unsupported(Unsupported::GetDirectionalDerivative) => {
                "fmi2GetDirectionalDerivative"
            }
            Self::Unsupported(Unsupported::SetRealInputDerivatives) => {
                "fmi2SetRealInputDerivatives"
            }
            Self::Unsupported(Unsupported::GetRealOutputDerivatives) => {
                "fmi2GetRealOutputDerivatives"
            }
            Self::Unsupported(Unsupported::CancelStep) => "fmi2CancelStep",
            Self::GetStatus(StatusQuery::Status) => "fmi2GetStatus",
            Self::GetStatus(StatusQuery::Real) => "fmi2GetRealStatus",
            Self::GetStatus(StatusQuery::Integer) => "fmi2GetIntegerStatus",
            Self::GetStatus(StatusQuery::Boolean) => "fmi2GetBooleanStatus",
            Self::GetStatus(StatusQuery::String) => "fmi2GetStringStatus",
        }
    }

    /// Whether the call is permitted in `phase` (table of section 4.2.4,
    /// restricted to the reachable states). The functions this layer does
    /// not provide pass, so that their bodies can say why they fail.
    pub(crate) const fn allowed_in(self, phase: Phase) -> bool {
        use Phase as P;
        match self {
            Self::SetDebugLogging
            | Self::Reset
            | Self::GetFmuState
            | Self::SetFmuState
            | Self::FreeFmuState
            | Self::SerializedFmuStateSize
            | Self::SerializeFmuState
            | Self::DeSerializeFmuState
            | Self::Unsupported(_) => true,
            Self::SetupExperiment | Self::EnterInitializationMode => {
                matches!(phase, P::Instantiated)
            }
            Self::ExitInitializationMode => matches!(phase, P::InitializationMode),
            Self::Terminate => matches!(phase, P::StepComplete | P::StepFailed),
            Self::Get(_) => !matches!(phase, P::Instantiated),
            Self::Set(_) => matches!(
                phase,
                P::Instantiated | P::InitializationMode | P::StepComplete
            ),
            Self::DoStep => matches!(phase, P::StepComplete),
            Self::GetStatus(_) => matches!(phase, P::StepComplete | P::StepFailed | P::Terminated),
        }
    }
}

/// Whether `fmi2Set*` may write `var` in `phase` (footnotes of the table of
/// section 4.2.4): before initialization everything with an exact or approx
/// start; in initialization mode what has an exact start and the inputs;
/// between steps the inputs and the tunable parameters. Constants and the
/// independent variable are never settable.
pub(crate) fn may_set(var: &Variable, phase: Phase) -> bool {
    if var.variability == Variability::Constant || var.causality == Causality::Independent {
        return false;
    }
    match phase {
        Phase::Instantiated => var.start_is_exact() || var.initial == Some(Initial::Approx),
        Phase::InitializationMode => var.start_is_exact(),
        Phase::StepComplete => {
            var.causality == Causality::Input
                || (var.causality == Causality::Parameter
                    && var.variability == Variability::Tunable)
        }
        Phase::StepFailed | Phase::Terminated | Phase::Error => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{RealVar, entry, real};

    #[test]
    fn settability_follows_the_footnotes() {
        let fixed = entry(real("p").parameter().start(1.0), RealVar::new(0));
        let tunable = entry(real("q").parameter().tunable().start(1.0), RealVar::new(0));
        let input = entry(real("u").input().start(0.0), RealVar::new(0));
        let output = entry(real("y").output(), RealVar::new(0));
        let guess = entry(real("g").output().approx().start(0.0), RealVar::new(0));
        let time = entry(real("t").independent(), RealVar::new(0));
        let table = [
            (fixed, [true, true, false]),
            (tunable, [true, true, true]),
            (input, [true, true, true]),
            (output, [false, false, false]),
            (guess, [true, false, false]),
            (time, [false, false, false]),
        ];
        let phases = [
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
        ];
        for (var, expected) in table {
            for (phase, ok) in phases.into_iter().zip(expected) {
                assert_eq!(may_set(&var, phase), ok, "{} in {}", var.name, phase.name());
            }
            assert!(!may_set(&var, Phase::Terminated));
        }
    }

    #[test]
    fn sequence_rules() {
        assert!(Call::DoStep.allowed_in(Phase::StepComplete));
        assert!(!Call::DoStep.allowed_in(Phase::StepFailed));
        assert!(!Call::Get(VarType::Real).allowed_in(Phase::Instantiated));
        assert!(Call::Get(VarType::Real).allowed_in(Phase::Error));
        assert!(!Call::Set(VarType::Real).allowed_in(Phase::Terminated));
        assert!(Call::Reset.allowed_in(Phase::Error));
        assert_eq!(
            Call::GetStatus(StatusQuery::Boolean).name(),
            "fmi2GetBooleanStatus"
        );
    }
}
