//! Importer-side helpers (feature `host`): the FMI 2.0 function table, filled
//! either from a test binary's own `export_fmu!` symbols
//! ([`linked_fmi2_api!`](crate::linked_fmi2_api!)) or from a packaged shared
//! library ([`LoadedFmu`]); a recording logger; a thin safe wrapper of one
//! instance; and the seeded [`misuse`] driver.
//!
//! The wrappers trust the function table: their safety rests on the
//! functions implementing FMI 2.0 as specified (which is what building the
//! table, by the macro or by `unsafe` loading, asserts).

pub mod misuse;

use std::ffi::{CStr, CString, c_char, c_int, c_void};
use std::path::Path;
use std::ptr;
use std::sync::Mutex;

use crate::registry::lock;
use crate::types::{
    Boolean, Byte, CO_SIMULATION, CallbackFunctions, CallbackLogger, Component, FALSE, FmiString,
    FmuState, Integer, Real, Status, StatusKind, TRUE, ValueReference,
};

macro_rules! fmi2_api {
    ($( $(#[$meta:meta])* $field:ident = $symbol:ident : $ty:ty ),* $(,)?) => {
        /// Every FMI 2.0 common and Co-Simulation function of one FMU.
        #[derive(Clone, Copy, Debug)]
        pub struct Fmi2Api {
            $( $(#[$meta])* #[doc = concat!("`", stringify!($symbol), "`")] pub $field: $ty, )*
        }

        impl Fmi2Api {
            /// Resolves every function in `library`.
            ///
            /// # Safety
            /// The symbols must have the FMI 2.0 signatures.
            unsafe fn resolve(library: &libloading::Library) -> Result<Self, libloading::Error> {
                Ok(Self {
                    $(
                        // SAFETY: the signature is the caller's contract.
                        $field: *unsafe { library.get::<$ty>(stringify!($symbol)) }?,
                    )*
                })
            }
        }
    };
}

fmi2_api! {
    get_types_platform = fmi2GetTypesPlatform: unsafe extern "C" fn() -> *const c_char,
    get_version = fmi2GetVersion: unsafe extern "C" fn() -> *const c_char,
    set_debug_logging = fmi2SetDebugLogging: unsafe extern "C" fn(Component, Boolean, usize, *const FmiString) -> c_int,
    instantiate = fmi2Instantiate: unsafe extern "C" fn(
        FmiString, c_int, FmiString, FmiString, *const CallbackFunctions, Boolean, Boolean,
    ) -> Component,
    free_instance = fmi2FreeInstance: unsafe extern "C" fn(Component),
    setup_experiment = fmi2SetupExperiment: unsafe extern "C" fn(Component, Boolean, Real, Real, Boolean, Real) -> c_int,
    enter_initialization_mode = fmi2EnterInitializationMode: unsafe extern "C" fn(Component) -> c_int,
    exit_initialization_mode = fmi2ExitInitializationMode: unsafe extern "C" fn(Component) -> c_int,
    terminate = fmi2Terminate: unsafe extern "C" fn(Component) -> c_int,
    reset = fmi2Reset: unsafe extern "C" fn(Component) -> c_int,
    get_real = fmi2GetReal: unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Real) -> c_int,
    get_integer = fmi2GetInteger: unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Integer) -> c_int,
    get_boolean = fmi2GetBoolean: unsafe extern "C" fn(Component, *const ValueReference, usize, *mut Boolean) -> c_int,
    get_string = fmi2GetString: unsafe extern "C" fn(Component, *const ValueReference, usize, *mut FmiString) -> c_int,
    set_real = fmi2SetReal: unsafe extern "C" fn(Component, *const ValueReference, usize, *const Real) -> c_int,
    set_integer = fmi2SetInteger: unsafe extern "C" fn(Component, *const ValueReference, usize, *const Integer) -> c_int,
    set_boolean = fmi2SetBoolean: unsafe extern "C" fn(Component, *const ValueReference, usize, *const Boolean) -> c_int,
    set_string = fmi2SetString: unsafe extern "C" fn(Component, *const ValueReference, usize, *const FmiString) -> c_int,
    get_fmu_state = fmi2GetFMUstate: unsafe extern "C" fn(Component, *mut FmuState) -> c_int,
    set_fmu_state = fmi2SetFMUstate: unsafe extern "C" fn(Component, FmuState) -> c_int,
    free_fmu_state = fmi2FreeFMUstate: unsafe extern "C" fn(Component, *mut FmuState) -> c_int,
    serialized_fmu_state_size = fmi2SerializedFMUstateSize: unsafe extern "C" fn(Component, FmuState, *mut usize) -> c_int,
    serialize_fmu_state = fmi2SerializeFMUstate: unsafe extern "C" fn(Component, FmuState, *mut Byte, usize) -> c_int,
    deserialize_fmu_state = fmi2DeSerializeFMUstate: unsafe extern "C" fn(Component, *const Byte, usize, *mut FmuState) -> c_int,
    get_directional_derivative = fmi2GetDirectionalDerivative: unsafe extern "C" fn(
        Component, *const ValueReference, usize, *const ValueReference, usize, *const Real, *mut Real,
    ) -> c_int,
    set_real_input_derivatives = fmi2SetRealInputDerivatives: unsafe extern "C" fn(
        Component, *const ValueReference, usize, *const Integer, *const Real,
    ) -> c_int,
    get_real_output_derivatives = fmi2GetRealOutputDerivatives: unsafe extern "C" fn(
        Component, *const ValueReference, usize, *const Integer, *mut Real,
    ) -> c_int,
    do_step = fmi2DoStep: unsafe extern "C" fn(Component, Real, Real, Boolean) -> c_int,
    cancel_step = fmi2CancelStep: unsafe extern "C" fn(Component) -> c_int,
    get_status = fmi2GetStatus: unsafe extern "C" fn(Component, c_int, *mut c_int) -> c_int,
    get_real_status = fmi2GetRealStatus: unsafe extern "C" fn(Component, c_int, *mut Real) -> c_int,
    get_integer_status = fmi2GetIntegerStatus: unsafe extern "C" fn(Component, c_int, *mut Integer) -> c_int,
    get_boolean_status = fmi2GetBooleanStatus: unsafe extern "C" fn(Component, c_int, *mut Boolean) -> c_int,
    get_string_status = fmi2GetStringStatus: unsafe extern "C" fn(Component, c_int, *mut FmiString) -> c_int,
}

/// The [`Fmi2Api`] of the functions `export_fmu!` defined in the calling
/// module (for tests that link the model into the test binary).
#[macro_export]
macro_rules! linked_fmi2_api {
    () => {
        $crate::host::Fmi2Api {
            get_types_platform: fmi2GetTypesPlatform,
            get_version: fmi2GetVersion,
            set_debug_logging: fmi2SetDebugLogging,
            instantiate: fmi2Instantiate,
            free_instance: fmi2FreeInstance,
            setup_experiment: fmi2SetupExperiment,
            enter_initialization_mode: fmi2EnterInitializationMode,
            exit_initialization_mode: fmi2ExitInitializationMode,
            terminate: fmi2Terminate,
            reset: fmi2Reset,
            get_real: fmi2GetReal,
            get_integer: fmi2GetInteger,
            get_boolean: fmi2GetBoolean,
            get_string: fmi2GetString,
            set_real: fmi2SetReal,
            set_integer: fmi2SetInteger,
            set_boolean: fmi2SetBoolean,
            set_string: fmi2SetString,
            get_fmu_state: fmi2GetFMUstate,
            set_fmu_state: fmi2SetFMUstate,
            free_fmu_state: fmi2FreeFMUstate,
            serialized_fmu_state_size: fmi2SerializedFMUstateSize,
            serialize_fmu_state: fmi2SerializeFMUstate,
            deserialize_fmu_state: fmi2DeSerializeFMUstate,
            get_directional_derivative: fmi2GetDirectionalDerivative,
            set_real_input_derivatives: fmi2SetRealInputDerivatives,
            get_real_output_derivatives: fmi2GetRealOutputDerivatives,
            do_step: fmi2DoStep,
            cancel_step: fmi2CancelStep,
            get_status: fmi2GetStatus,
            get_real_status: fmi2GetRealStatus,
            get_integer_status: fmi2GetIntegerStatus,
            get_boolean_status: fmi2GetBooleanStatus,
            get_string_status: fmi2GetStringStatus,
        }
    };
}

/// A shared library loaded with libloading, and its function table (valid
/// while this value lives).
pub struct LoadedFmu {
    api: Fmi2Api,
    _library: libloading::Library,
}

impl LoadedFmu {
    /// Loads the FMU binary at `path` (e.g. `binaries/linux64/<id>.so` of an
    /// unpacked FMU) and resolves all FMI 2.0 Co-Simulation functions.
    ///
    /// # Safety
    /// Loading runs the library's initialisers; its `fmi2*` symbols must have
    /// the FMI 2.0 signatures.
    pub unsafe fn load(path: &Path) -> Result<Self, libloading::Error> {
        // SAFETY: caller contract.
        let library = unsafe { libloading::Library::new(path) }?;
        // SAFETY: caller contract.
        let api = unsafe { Fmi2Api::resolve(&library) }?;
        Ok(Self {
            api,
            _library: library,
        })
    }

    /// The function table.
    pub fn api(&self) -> &Fmi2Api {
        &self.api
    }
}

/// One message received by a [`LogBook`].
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct LogRecord {
    /// `instanceName` argument.
    pub instance: String,
    /// `status` argument (None if not an fmi2Status).
    pub status: Option<Status>,
    /// `category` argument.
    pub category: String,
    /// The message: the variadic argument when the format is `"%s"`,
    /// otherwise the format itself.
    pub message: String,
}

/// Collects logger messages; its address is the `componentEnvironment`.
/// It must outlive every instance created with its [`callbacks`](Self::callbacks).
#[derive(Debug, Default)]
pub struct LogBook {
    records: Mutex<Vec<LogRecord>>,
}

impl LogBook {
    /// An empty log book.
    pub fn new() -> Self {
        Self::default()
    }

    /// Callbacks whose logger records into `self`.
    pub fn callbacks(&self) -> CallbackFunctions {
        CallbackFunctions {
            logger: Some(recording_logger()),
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: ptr::from_ref(self).cast_mut().cast(),
        }
    }

    /// Removes and returns the messages received so far.
    pub fn take(&self) -> Vec<LogRecord> {
        std::mem::take(&mut *lock(&self.records))
    }
}

/// # Safety
/// Non-NULL pointers must be NUL-terminated strings.
unsafe fn owned(s: FmiString) -> String {
    if s.is_null() {
        return String::new();
    }
    // SAFETY: caller contract.
    unsafe { CStr::from_ptr(s) }.to_string_lossy().into_owned()
}

/// Non-variadic receiver of `logger(env, name, status, category, "%s", text)`.
///
/// Stable Rust cannot define a variadic function, so this six-argument
/// function is called through the variadic `fmi2CallbackLogger` type. On the
/// System V x86-64 and AAPCS64 (Linux) ABIs a variadic pointer argument is
/// passed exactly like a fixed one, so the text arrives as `arg`; on Apple
/// arm64, where variadic arguments go to the stack, only the format is
/// recorded.
unsafe extern "C" fn record(
    environment: *mut c_void,
    instance: FmiString,
    status: c_int,
    category: FmiString,
    format: FmiString,
    arg: FmiString,
) {
    if environment.is_null() {
        return;
    }
    // SAFETY: the environment is the address of a live LogBook (its contract).
    let book = unsafe { &*environment.cast::<LogBook>() };
    // SAFETY: the FMU passes NUL-terminated strings.
    let format = unsafe { owned(format) };
    let variadic_in_register = !cfg!(all(target_vendor = "apple", target_arch = "aarch64"));
    let message = if format == "%s" && variadic_in_register {
        // SAFETY: with format "%s" the single variadic argument is a string.
        unsafe { owned(arg) }
    } else {
        format
    };
    let entry = LogRecord {
        // SAFETY: as above.
        instance: unsafe { owned(instance) },
        status: Status::from_code(status),
        // SAFETY: as above.
        category: unsafe { owned(category) },
        message,
    };
    lock(&book.records).push(entry);
}

fn recording_logger() -> CallbackLogger {
    let fixed: unsafe extern "C" fn(
        *mut c_void,
        FmiString,
        c_int,
        FmiString,
        FmiString,
        FmiString,
    ) = record;
    // SAFETY: same size (function pointers); calling it through the variadic
    // type is sound on the ABIs named at `record`, where a variadic `char*`
    // argument is passed like the sixth fixed one.
    unsafe {
        std::mem::transmute::<
            unsafe extern "C" fn(*mut c_void, FmiString, c_int, FmiString, FmiString, FmiString),
            CallbackLogger,
        >(fixed)
    }
}

fn status(code: c_int) -> Status {
    Status::from_code(code).unwrap_or(Status::Fatal)
}

fn ok_or<T>(code: c_int, value: T) -> Result<T, Status> {
    match status(code) {
        Status::Ok => Ok(value),
        other => Err(other),
    }
}

/// An FMI string argument (interior NULs removed).
fn c_text(s: &str) -> CString {
    CString::new(s.replace('\0', "")).unwrap_or_default()
}

/// A saved FMU state of a [`HostInstance`] (freed with the instance unless
/// freed explicitly).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct HostState(pub FmuState);

/// One Co-Simulation instance driven through an [`Fmi2Api`], freed on drop.
/// Methods mirror the FMI calls, with slices instead of pointer/length pairs.
pub struct HostInstance<'a> {
    api: &'a Fmi2Api,
    component: Component,
}

impl<'a> HostInstance<'a> {
    /// `fmi2Instantiate` (Co-Simulation); `None` if the FMU returned NULL.
    pub fn instantiate(
        api: &'a Fmi2Api,
        name: &str,
        guid: &str,
        resource_location: Option<&str>,
        callbacks: &CallbackFunctions,
        logging_on: bool,
    ) -> Option<Self> {
        let name = c_text(name);
        let guid = c_text(guid);
        let resource = resource_location.map(c_text);
        // SAFETY: valid NUL-terminated strings and callbacks for the call.
        let component = unsafe {
            (api.instantiate)(
                name.as_ptr(),
                CO_SIMULATION,
                guid.as_ptr(),
                resource.as_ref().map_or(ptr::null(), |r| r.as_ptr()),
                callbacks,
                FALSE,
                if logging_on { TRUE } else { FALSE },
            )
        };
        (!component.is_null()).then_some(Self { api, component })
    }

    /// The raw component handle.
    pub fn component(&self) -> Component {
        self.component
    }

    /// `fmi2SetDebugLogging`.
    pub fn set_debug_logging(&self, on: bool, categories: &[&str]) -> Status {
        let owned: Vec<CString> = categories.iter().map(|c| c_text(c)).collect();
        let ptrs: Vec<FmiString> = owned.iter().map(|c| c.as_ptr()).collect();
        // SAFETY: `ptrs` holds `len` valid strings.
        status(unsafe {
            (self.api.set_debug_logging)(
                self.component,
                if on { TRUE } else { FALSE },
                ptrs.len(),
                ptrs.as_ptr(),
            )
        })
    }

    /// `fmi2SetupExperiment`.
    pub fn setup_experiment(
        &self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> Status {
        let flag = |o: Option<f64>| if o.is_some() { TRUE } else { FALSE };
        // SAFETY: plain values.
        status(unsafe {
            (self.api.setup_experiment)(
                self.component,
                flag(tolerance),
                tolerance.unwrap_or(0.0),
                start,
                flag(stop),
                stop.unwrap_or(0.0),
            )
        })
    }

    /// `fmi2EnterInitializationMode`.
    pub fn enter_initialization_mode(&self) -> Status {
        // SAFETY: plain values.
        status(unsafe { (self.api.enter_initialization_mode)(self.component) })
    }

    /// `fmi2ExitInitializationMode`.
    pub fn exit_initialization_mode(&self) -> Status {
        // SAFETY: plain values.
        status(unsafe { (self.api.exit_initialization_mode)(self.component) })
    }

    /// `fmi2DoStep`.
    pub fn do_step(&self, t: f64, h: f64) -> Status {
        // SAFETY: plain values.
        status(unsafe { (self.api.do_step)(self.component, t, h, FALSE) })
    }

    /// `fmi2Terminate`.
    pub fn terminate(&self) -> Status {
        // SAFETY: plain values.
        status(unsafe { (self.api.terminate)(self.component) })
    }

    /// `fmi2Reset`.
    pub fn reset(&self) -> Status {
        // SAFETY: plain values.
        status(unsafe { (self.api.reset)(self.component) })
    }

    fn get_raw<T: Copy + Default>(
        &self,
        f: unsafe extern "C" fn(Component, *const ValueReference, usize, *mut T) -> c_int,
        vrs: &[ValueReference],
    ) -> Result<Vec<T>, Status> {
        let mut out = vec![T::default(); vrs.len()];
        // SAFETY: both arrays hold `vrs.len()` elements.
        let code = unsafe { f(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr()) };
        ok_or(code, out)
    }

    fn set_raw<T>(
        &self,
        f: unsafe extern "C" fn(Component, *const ValueReference, usize, *const T) -> c_int,
        vrs: &[ValueReference],
        values: &[T],
    ) -> Status {
        if vrs.len() != values.len() {
            return Status::Error;
        }
        // SAFETY: both arrays hold `vrs.len()` elements.
        status(unsafe { f(self.component, vrs.as_ptr(), vrs.len(), values.as_ptr()) })
    }

    /// `fmi2GetReal`.
    pub fn get_real(&self, vrs: &[ValueReference]) -> Result<Vec<f64>, Status> {
        self.get_raw(self.api.get_real, vrs)
    }

    /// `fmi2GetInteger`.
    pub fn get_integer(&self, vrs: &[ValueReference]) -> Result<Vec<i32>, Status> {
        self.get_raw(self.api.get_integer, vrs)
    }

    /// `fmi2GetBoolean`.
    pub fn get_boolean(&self, vrs: &[ValueReference]) -> Result<Vec<bool>, Status> {
        let raw = self.get_raw(self.api.get_boolean, vrs)?;
        Ok(raw.into_iter().map(|b| b != FALSE).collect())
    }

    /// `fmi2GetString` (copied immediately, as the pointers are short-lived).
    pub fn get_string(&self, vrs: &[ValueReference]) -> Result<Vec<String>, Status> {
        let mut out = vec![ptr::null::<c_char>(); vrs.len()];
        // SAFETY: both arrays hold `vrs.len()` elements.
        let code = unsafe {
            (self.api.get_string)(self.component, vrs.as_ptr(), vrs.len(), out.as_mut_ptr())
        };
        // SAFETY: on success every element is a NUL-terminated string valid
        // until the next call on this instance.
        ok_or(code, ()).map(|()| out.into_iter().map(|p| unsafe { owned(p) }).collect())
    }

    /// `fmi2SetReal`.
    pub fn set_real(&self, vrs: &[ValueReference], values: &[f64]) -> Status {
        self.set_raw(self.api.set_real, vrs, values)
    }

    /// `fmi2SetInteger`.
    pub fn set_integer(&self, vrs: &[ValueReference], values: &[i32]) -> Status {
        self.set_raw(self.api.set_integer, vrs, values)
    }

    /// `fmi2SetBoolean`.
    pub fn set_boolean(&self, vrs: &[ValueReference], values: &[bool]) -> Status {
        let raw: Vec<Boolean> = values
            .iter()
            .map(|&b| if b { TRUE } else { FALSE })
            .collect();
        self.set_raw(self.api.set_boolean, vrs, &raw)
    }

    /// `fmi2SetString`.
    pub fn set_string(&self, vrs: &[ValueReference], values: &[&str]) -> Status {
        let owned: Vec<CString> = values.iter().map(|s| c_text(s)).collect();
        let ptrs: Vec<FmiString> = owned.iter().map(|c| c.as_ptr()).collect();
        self.set_raw(self.api.set_string, vrs, &ptrs)
    }

    /// `fmi2GetFMUstate` into a new state.
    pub fn get_state(&self) -> Result<HostState, Status> {
        let mut state: FmuState = ptr::null_mut();
        // SAFETY: `state` is a valid out-parameter.
        let code = unsafe { (self.api.get_fmu_state)(self.component, &mut state) };
        ok_or(code, HostState(state))
    }

    /// `fmi2SetFMUstate`.
    pub fn set_state(&self, state: HostState) -> Status {
        // SAFETY: plain handle.
        status(unsafe { (self.api.set_fmu_state)(self.component, state.0) })
    }

    /// `fmi2FreeFMUstate`.
    pub fn free_state(&self, state: HostState) -> Status {
        let mut raw = state.0;
        // SAFETY: `raw` is a valid in/out parameter.
        status(unsafe { (self.api.free_fmu_state)(self.component, &mut raw) })
    }

    /// `fmi2SerializedFMUstateSize` + `fmi2SerializeFMUstate`.
    pub fn serialize_state(&self, state: HostState) -> Result<Vec<u8>, Status> {
        let mut size = 0usize;
        // SAFETY: `size` is a valid out-parameter.
        let code =
            unsafe { (self.api.serialized_fmu_state_size)(self.component, state.0, &mut size) };
        ok_or(code, ())?;
        let mut bytes = vec![0u8; size];
        // SAFETY: `bytes` holds `size` bytes.
        let code = unsafe {
            (self.api.serialize_fmu_state)(
                self.component,
                state.0,
                bytes.as_mut_ptr().cast::<Byte>(),
                size,
            )
        };
        ok_or(code, bytes)
    }

    /// `fmi2DeSerializeFMUstate` into a new state.
    pub fn deserialize_state(&self, bytes: &[u8]) -> Result<HostState, Status> {
        let mut state: FmuState = ptr::null_mut();
        // SAFETY: `bytes` holds `len` bytes; `state` is a valid out-parameter.
        let code = unsafe {
            (self.api.deserialize_fmu_state)(
                self.component,
                bytes.as_ptr().cast::<Byte>(),
                bytes.len(),
                &mut state,
            )
        };
        ok_or(code, HostState(state))
    }

    /// `fmi2GetRealStatus`.
    pub fn real_status(&self, kind: StatusKind) -> Result<f64, Status> {
        let mut value = f64::NAN;
        // SAFETY: `value` is a valid out-parameter.
        let code = unsafe { (self.api.get_real_status)(self.component, kind as c_int, &mut value) };
        ok_or(code, value)
    }

    /// `fmi2GetBooleanStatus`.
    pub fn boolean_status(&self, kind: StatusKind) -> Result<bool, Status> {
        let mut value = FALSE;
        // SAFETY: `value` is a valid out-parameter.
        let code =
            unsafe { (self.api.get_boolean_status)(self.component, kind as c_int, &mut value) };
        ok_or(code, ()).map(|()| value != FALSE)
    }
}

impl Drop for HostInstance<'_> {
    fn drop(&mut self) {
        // SAFETY: the component came from this API's `fmi2Instantiate`.
        unsafe { (self.api.free_instance)(self.component) }
    }
}
