//! C-level types of the FMI 2.0 API, as declared by `fmi2TypesPlatform.h` and
//! `fmi2FunctionTypes.h` (platform "default").
//!
//! Enumerations that arrive *from* the importer (`fmi2Type`, `fmi2StatusKind`)
//! are plain `c_int` at the boundary: a Rust `enum` parameter holding an
//! out-of-range value would be undefined behaviour, so they are decoded with
//! the checked `from_code` constructors instead.

use std::ffi::{CStr, c_char, c_int, c_void};

/// `fmi2Component`: the opaque instance handle returned by `fmi2Instantiate`.
pub type Component = *mut c_void;
/// `fmi2ComponentEnvironment`: importer data handed back to the callbacks.
pub type ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: opaque handle of a saved FMU state.
pub type FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type ValueReference = u32;
/// `fmi2Real`.
pub type Real = f64;
/// `fmi2Integer`.
pub type Integer = c_int;
/// `fmi2Boolean` (`fmi2True` = 1, `fmi2False` = 0).
pub type Boolean = c_int;
/// `fmi2String`: NUL-terminated, UTF-8 in this implementation.
pub type FmiString = *const c_char;
/// `fmi2Byte`, the element of serialized FMU states.
pub type Byte = c_char;

/// `fmi2True`.
pub const TRUE: Boolean = 1;
/// `fmi2False`.
pub const FALSE: Boolean = 0;

/// Value of `fmi2GetTypesPlatform`.
pub const TYPES_PLATFORM: &CStr = c"default";
/// Value of `fmi2GetVersion`.
pub const VERSION: &CStr = c"2.0";

/// `fmi2Status`, ordered by severity so that `max` combines statuses.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord, Hash)]
pub enum Status {
    /// `fmi2OK`
    Ok = 0,
    /// `fmi2Warning`
    Warning = 1,
    /// `fmi2Discard`
    Discard = 2,
    /// `fmi2Error`
    Error = 3,
    /// `fmi2Fatal`
    Fatal = 4,
    /// `fmi2Pending`
    Pending = 5,
}

impl Status {
    /// The C value returned across the boundary.
    pub const fn code(self) -> c_int {
        self as c_int
    }

    /// Decodes a status returned by an FMU (importer side); `None` for values
    /// outside the enumeration.
    pub const fn from_code(code: c_int) -> Option<Self> {
        Some(match code {
            0 => Self::Ok,
            1 => Self::Warning,
            2 => Self::Discard,
            3 => Self::Error,
            4 => Self::Fatal,
            5 => Self::Pending,
            _ => return None,
        })
    }
}

/// `fmi2Type` value requesting Model Exchange (refused by this layer).
pub const MODEL_EXCHANGE: c_int = 0;
/// `fmi2Type` value requesting Co-Simulation.
pub const CO_SIMULATION: c_int = 1;

/// `fmi2StatusKind`: what `fmi2GetXxxStatus` is asked about.
#[repr(i32)]
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum StatusKind {
    /// `fmi2DoStepStatus` (asynchronous steps only).
    DoStepStatus = 0,
    /// `fmi2PendingStatus` (asynchronous steps only).
    PendingStatus = 1,
    /// `fmi2LastSuccessfulTime`.
    LastSuccessfulTime = 2,
    /// `fmi2Terminated`.
    Terminated = 3,
}

impl StatusKind {
    /// Checked decoding of the C enumeration value.
    pub const fn from_code(code: c_int) -> Option<Self> {
        Some(match code {
            0 => Self::DoStepStatus,
            1 => Self::PendingStatus,
            2 => Self::LastSuccessfulTime,
            3 => Self::Terminated,
            _ => return None,
        })
    }
}

/// `fmi2CallbackLogger`. The FMU always calls it with the format `"%s"` and
/// the message as the single variadic argument.
pub type CallbackLogger = unsafe extern "C" fn(
    component_environment: ComponentEnvironment,
    instance_name: FmiString,
    status: c_int,
    category: FmiString,
    message: FmiString,
    ...
);
/// `fmi2CallbackAllocateMemory` (never called: the FMU declares
/// `canNotUseMemoryManagementFunctions="true"`).
pub type CallbackAllocateMemory = unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void;
/// `fmi2CallbackFreeMemory` (never called, see above).
pub type CallbackFreeMemory = unsafe extern "C" fn(obj: *mut c_void);
/// `fmi2StepFinished` (never called: no asynchronous steps).
pub type StepFinished =
    unsafe extern "C" fn(component_environment: ComponentEnvironment, status: c_int);

/// `fmi2CallbackFunctions`. Every function pointer may be NULL, hence `Option`
/// (same layout as a nullable C function pointer).
#[repr(C)]
#[derive(Clone, Copy, Debug)]
pub struct CallbackFunctions {
    /// Message sink; NULL means "no logging".
    pub logger: Option<CallbackLogger>,
    /// Importer allocator.
    pub allocate_memory: Option<CallbackAllocateMemory>,
    /// Importer deallocator.
    pub free_memory: Option<CallbackFreeMemory>,
    /// Completion callback of asynchronous steps.
    pub step_finished: Option<StepFinished>,
    /// Passed back unchanged as the first logger argument.
    pub component_environment: ComponentEnvironment,
}
