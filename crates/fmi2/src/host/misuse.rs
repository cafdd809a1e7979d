//! Seeded random misuse of an FMU through an [`Fmi2Api`].
//!
//! The driver keeps a shadow of every instance it created (state-machine
//! state, time, experiment, its FMU states) and, for each random call,
//! decides from the FMI 2.0 rules alone whether the call is legal. It then
//! checks:
//! * an illegal call (wrong state, NULL array with n > 0, unknown or
//!   wrongly typed value reference, write to a non-settable variable, NaN,
//!   bad step size or communication point, freed/foreign/random component
//!   or FMU state, damaged serialized state, unsupported function) returns
//!   fmi2Error, and an error message was logged if the component was live;
//! * a legal call returns fmi2OK (fmi2Discard/fmi2Warning where the
//!   standard says so); calls whose outcome depends on the model
//!   (initialization, steps, reset, restore) may also fail, which the
//!   shadow follows into the error state;
//! * nothing crashes.
//!
//! The rules are written out here independently of the layer's own tables,
//! so the driver is an oracle for the layer rather than a copy of it.

use std::collections::BTreeMap;
use std::ffi::{CStr, CString, c_char, c_int};
use std::ptr;

use super::{Fmi2Api, LogBook};
use crate::types::{
    Boolean, Byte, CO_SIMULATION, CallbackFunctions, Component, FALSE, FmiString, FmuState,
    Integer, MODEL_EXCHANGE, Real, Status, TRUE, ValueReference,
};
use crate::variables::{Causality, Initial, Start, VarType, Variability, Variable};

/// What to run.
#[derive(Clone, Debug)]
pub struct MisuseConfig {
    /// Seed of the random sequence (same seed, same calls).
    pub seed: u64,
    /// Number of FMI calls.
    pub calls: usize,
    /// Most instances alive at once.
    pub max_instances: usize,
    /// `fmuResourceLocation` for valid instantiations.
    pub resource_location: Option<String>,
}

impl MisuseConfig {
    /// `calls` calls from `seed`, up to 3 instances, no resources.
    pub fn new(seed: u64, calls: usize) -> Self {
        Self {
            seed,
            calls,
            max_instances: 3,
            resource_location: None,
        }
    }
}

/// Legal and illegal calls made of one function.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Counts {
    /// Calls the rules allow.
    pub legal: usize,
    /// Calls the rules forbid.
    pub illegal: usize,
}

/// Outcome of [`run`].
#[derive(Clone, Debug, Default)]
pub struct MisuseReport {
    /// FMI calls made.
    pub calls: usize,
    /// Per FMI function name.
    pub counts: BTreeMap<&'static str, Counts>,
    /// Every deviation from the expected behaviour.
    pub violations: Vec<String>,
}

struct Rng(u64);

impl Rng {
    /// SplitMix64.
    fn next(&mut self) -> u64 {
        self.0 = self.0.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = self.0;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^ (z >> 31)
    }

    fn below(&mut self, n: usize) -> usize {
        if n == 0 {
            0
        } else {
            (self.next() % n as u64) as usize
        }
    }

    fn unit(&mut self) -> f64 {
        (self.next() >> 11) as f64 / (1u64 << 53) as f64
    }

    fn sym(&mut self) -> f64 {
        2.0 * self.unit() - 1.0
    }

    fn chance(&mut self, p: f64) -> bool {
        self.unit() < p
    }

    fn pick<'t, T>(&mut self, items: &'t [T]) -> Option<&'t T> {
        items.get(self.below(items.len()))
    }
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Phase {
    Instantiated,
    Init,
    StepComplete,
    StepFailed,
    Terminated,
    Error,
}

#[derive(Clone, Copy, Debug)]
struct Saved {
    phase: Phase,
    time: f64,
    start: f64,
    stop: Option<f64>,
}

struct Live {
    c: Component,
    shadow: Saved,
    states: Vec<(FmuState, Saved)>,
    /// Instantiated with a logger (so its errors must be logged).
    has_logger: bool,
}

#[derive(Clone, Copy, Debug)]
enum Expect {
    Exactly(Status),
    /// Legal, but the model decides between these.
    Model(&'static [Status]),
}

const OK_OR_ERROR: &[Status] = &[Status::Ok, Status::Error];
const STEP_OUTCOMES: &[Status] = &[Status::Ok, Status::Discard, Status::Error];

#[derive(Clone, Copy)]
enum Target {
    Live(usize),
    Bad(Component),
}

fn settable(v: &Variable, phase: Phase) -> bool {
    let exact = v.initial == Some(Initial::Exact) || v.causality == Causality::Input;
    if v.variability == Variability::Constant || v.causality == Causality::Independent {
        return false;
    }
    match phase {
        Phase::Instantiated => exact || v.initial == Some(Initial::Approx),
        Phase::Init => exact,
        Phase::StepComplete => {
            v.causality == Causality::Input
                || (v.causality == Causality::Parameter && v.variability == Variability::Tunable)
        }
        _ => false,
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0)
}

/// Value arrays of one type for a set call.
enum Payload {
    Real(Vec<Real>),
    Integer(Vec<Integer>),
    Boolean(Vec<Boolean>),
    String(Vec<CString>, bool),
}

struct Driver<'a> {
    api: &'a Fmi2Api,
    guid: CString,
    table: &'a [Variable],
    config: &'a MisuseConfig,
    rng: Rng,
    log: Box<LogBook>,
    live: Vec<Live>,
    freed: Vec<Component>,
    dead_states: Vec<FmuState>,
    blobs: Vec<(Vec<u8>, Saved)>,
    report: MisuseReport,
}

/// Runs `config.calls` random calls against the FMU `guid` with variable
/// table `table` and reports every violation.
///
/// # Safety
/// `api` must be an FMU built with this crate (or one as defensive): the
/// driver passes freed, foreign and random component and FMU-state handles,
/// which only a registry-checking FMU survives. All arrays it passes are
/// valid for their stated lengths.
pub unsafe fn run(
    api: &Fmi2Api,
    guid: &str,
    table: &[Variable],
    config: &MisuseConfig,
) -> MisuseReport {
    let mut driver = Driver {
        api,
        guid: CString::new(guid).unwrap_or_default(),
        table,
        config,
        rng: Rng(config.seed),
        log: Box::new(LogBook::new()),
        live: Vec::new(),
        freed: Vec::new(),
        dead_states: Vec::new(),
        blobs: Vec::new(),
        report: MisuseReport::default(),
    };
    while driver.report.calls < config.calls {
        driver.random_call();
    }
    for live in std::mem::take(&mut driver.live) {
        // SAFETY: a live component of this API.
        unsafe { (api.free_instance)(live.c) };
    }
    driver.report
}

impl Driver<'_> {
    fn random_call(&mut self) {
        let target = self.target();
        // Bias towards stepping, so that long legal step sequences occur.
        if self.phase(target) == Some(Phase::StepComplete) && self.rng.chance(0.3) {
            return self.do_step(target);
        }
        match self.rng.below(21) {
            0 => self.instantiate(),
            1 if self.rng.chance(0.3) => self.free_instance(target),
            1 => self.platform_strings(),
            2 => self.set_debug_logging(target),
            3 => self.setup_experiment(target),
            4 => self.enter_initialization_mode(target),
            5 => self.exit_initialization_mode(target),
            6 => self.terminate(target),
            7 if self.rng.chance(0.3) => self.reset(target),
            7 | 8 => self.get(target),
            9 | 10 => self.set(target),
            11 => self.get_fmu_state(target),
            12 => self.set_fmu_state(target),
            13 => self.free_fmu_state(target),
            14 => self.serialize(target),
            15 => self.deserialize(target),
            16 => self.unsupported(target),
            17 | 18 => self.do_step(target),
            _ => self.status_query(target),
        }
    }

    // ----- bookkeeping -------------------------------------------------

    fn target(&mut self) -> Target {
        if !self.live.is_empty() && self.rng.chance(0.85) {
            return Target::Live(self.rng.below(self.live.len()));
        }
        let live: Vec<usize> = self.live.iter().map(|l| l.c.addr()).collect();
        let candidate = match self.rng.below(4) {
            0 => ptr::null_mut(),
            1 => self
                .rng
                .pick(&self.freed)
                .copied()
                .unwrap_or(ptr::null_mut()),
            2 => ptr::without_provenance_mut(1 + self.rng.below(64)),
            _ => ptr::without_provenance_mut(self.rng.next() as usize),
        };
        if live.contains(&candidate.addr()) {
            Target::Bad(ptr::null_mut())
        } else {
            Target::Bad(candidate)
        }
    }

    fn component(&self, target: Target) -> Component {
        match target {
            Target::Live(i) => self.live[i].c,
            Target::Bad(c) => c,
        }
    }

    fn phase(&self, target: Target) -> Option<Phase> {
        match target {
            Target::Live(i) => Some(self.live[i].shadow.phase),
            Target::Bad(_) => None,
        }
    }

    fn logs(&self, target: Target) -> bool {
        matches!(target, Target::Live(i) if self.live[i].has_logger)
    }

    fn shadow(&mut self, target: Target) -> Option<&mut Saved> {
        match target {
            Target::Live(i) => Some(&mut self.live[i].shadow),
            Target::Bad(_) => None,
        }
    }

    /// Records one call and compares its status with the expectation.
    fn check(
        &mut self,
        name: &'static str,
        legal: bool,
        expect: Expect,
        code: c_int,
        logged: bool,
    ) -> Option<Status> {
        self.report.calls += 1;
        let counts = self.report.counts.entry(name).or_default();
        if legal {
            counts.legal += 1;
        } else {
            counts.illegal += 1;
        }
        let observed = Status::from_code(code);
        let fits = match expect {
            Expect::Exactly(s) => observed == Some(s),
            Expect::Model(set) => observed.is_some_and(|o| set.contains(&o)),
        };
        let n = self.report.calls;
        let kind = if legal { "legal" } else { "illegal" };
        if !fits {
            self.report.violations.push(format!(
                "call {n}: {kind} {name} returned {observed:?} (code {code}), expected {expect:?}"
            ));
        }
        let records = self.log.take();
        if logged
            && observed == Some(Status::Error)
            && !records.iter().any(|r| r.status == Some(Status::Error))
        {
            self.report.violations.push(format!(
                "call {n}: {kind} {name} returned fmi2Error without logging an error"
            ));
        }
        observed
    }

    /// Common check of calls that only need a legal state (or are illegal).
    fn plain(&mut self, name: &'static str, target: Target, legal: bool, code: c_int) -> bool {
        let expect = Expect::Exactly(if legal { Status::Ok } else { Status::Error });
        let logged = self.logs(target);
        self.check(name, legal, expect, code, logged) == Some(Status::Ok) && legal
    }

    fn model_call(
        &mut self,
        name: &'static str,
        target: Target,
        legal: bool,
        code: c_int,
    ) -> Option<Status> {
        let expect = if legal {
            Expect::Model(OK_OR_ERROR)
        } else {
            Expect::Exactly(Status::Error)
        };
        let logged = self.logs(target);
        let observed = self.check(name, legal, expect, code, logged);
        if legal
            && observed == Some(Status::Error)
            && let Some(s) = self.shadow(target)
        {
            s.phase = Phase::Error;
        }
        observed.filter(|_| legal)
    }

    // ----- life cycle ----------------------------------------------------

    fn platform_strings(&mut self) {
        // SAFETY: no arguments.
        let (platform, version) =
            unsafe { ((self.api.get_types_platform)(), (self.api.get_version)()) };
        for (name, p, want) in [
            ("fmi2GetTypesPlatform", platform, "default"),
            ("fmi2GetVersion", version, "2.0"),
        ] {
            self.report.calls += 1;
            self.report.counts.entry(name).or_default().legal += 1;
            // SAFETY: the FMU returns static NUL-terminated strings.
            let got =
                (!p.is_null()).then(|| unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned());
            if got.as_deref() != Some(want) {
                self.report
                    .violations
                    .push(format!("{name} returned {got:?}"));
            }
        }
    }

    fn instantiate(&mut self) {
        let valid_name = CString::from(c"misuse");
        let blank = CString::from(c"  ");
        let wrong_guid = CString::from(c"{not-the-guid}");
        let callbacks: CallbackFunctions = self.log.callbacks();
        let with_logger = self.rng.chance(0.8);
        let functions: *const CallbackFunctions =
            if with_logger { &callbacks } else { ptr::null() };
        let resource = self
            .config
            .resource_location
            .as_deref()
            .map(|r| CString::new(r).unwrap_or_default());
        let resource_ptr = resource.as_ref().map_or(ptr::null(), |r| r.as_ptr());
        let full = self.live.len() >= self.config.max_instances;
        let variant = if full {
            1 + self.rng.below(5)
        } else {
            self.rng.below(8)
        };
        let (name, fmu_type, guid): (*const c_char, c_int, *const c_char) = match variant {
            1 => (valid_name.as_ptr(), CO_SIMULATION, wrong_guid.as_ptr()),
            2 => (valid_name.as_ptr(), MODEL_EXCHANGE, self.guid.as_ptr()),
            3 => (valid_name.as_ptr(), 7, self.guid.as_ptr()),
            4 => (
                if self.rng.chance(0.5) {
                    ptr::null()
                } else {
                    blank.as_ptr()
                },
                CO_SIMULATION,
                self.guid.as_ptr(),
            ),
            5 => (valid_name.as_ptr(), CO_SIMULATION, ptr::null()),
            _ => (valid_name.as_ptr(), CO_SIMULATION, self.guid.as_ptr()),
        };
        let legal = !matches!(variant, 1..=5);
        let logging_on = if self.rng.chance(0.5) { TRUE } else { FALSE };
        // SAFETY: all strings are NUL-terminated or NULL, callbacks valid.
        let c = unsafe {
            (self.api.instantiate)(
                name,
                fmu_type,
                guid,
                resource_ptr,
                functions,
                FALSE,
                logging_on,
            )
        };
        self.report.calls += 1;
        let counts = self.report.counts.entry("fmi2Instantiate").or_default();
        if legal {
            counts.legal += 1;
        } else {
            counts.illegal += 1;
        }
        let records = self.log.take();
        let n = self.report.calls;
        match (legal, c.is_null()) {
            (true, false) => self.live.push(Live {
                c,
                shadow: Saved {
                    phase: Phase::Instantiated,
                    time: 0.0,
                    start: 0.0,
                    stop: None,
                },
                states: Vec::new(),
                has_logger: with_logger,
            }),
            (true, true) => self
                .report
                .violations
                .push(format!("call {n}: valid fmi2Instantiate returned NULL")),
            (false, false) => {
                self.report.violations.push(format!(
                    "call {n}: invalid fmi2Instantiate (variant {variant}) returned an instance"
                ));
                // SAFETY: returned by this API.
                unsafe { (self.api.free_instance)(c) };
            }
            (false, true) => {
                if with_logger && !records.iter().any(|r| r.status == Some(Status::Error)) {
                    self.report
                        .violations
                        .push(format!("call {n}: refused fmi2Instantiate logged no error"));
                }
            }
        }
    }

    fn free_instance(&mut self, target: Target) {
        let c = self.component(target);
        // SAFETY: any handle value is acceptable to a registry-checking FMU.
        unsafe { (self.api.free_instance)(c) };
        self.report.calls += 1;
        let counts = self.report.counts.entry("fmi2FreeInstance").or_default();
        match target {
            Target::Live(i) => {
                counts.legal += 1;
                let live = self.live.swap_remove(i);
                self.freed.push(live.c);
                self.dead_states.extend(live.states.iter().map(|(s, _)| *s));
            }
            Target::Bad(_) => counts.illegal += 1,
        }
        self.log.take();
    }

    fn set_debug_logging(&mut self, target: Target) {
        let names = [
            c"logEvents",
            c"logStatusError",
            c"logAll",
            c"logStatusWarning",
            c"noSuchCategory",
        ];
        let variant = self.rng.below(5);
        let mut list: Vec<FmiString> = (0..self.rng.below(3) + 1)
            .map(|_| names[self.rng.below(4)].as_ptr())
            .collect();
        let (n, array, expect_ok) = match variant {
            0 => (0, ptr::null(), Some(Status::Ok)),
            1 => (list.len(), list.as_ptr(), Some(Status::Ok)),
            2 => {
                list.push(names[4].as_ptr());
                (list.len(), list.as_ptr(), Some(Status::Warning))
            }
            3 => (2, ptr::null(), None),
            _ => {
                list.push(ptr::null());
                (list.len(), list.as_ptr(), None)
            }
        };
        let on = if self.rng.chance(0.5) { TRUE } else { FALSE };
        let c = self.component(target);
        // SAFETY: `array` is NULL or holds `n` entries.
        let code = unsafe { (self.api.set_debug_logging)(c, on, n, array) };
        let legal = self.phase(target).is_some() && expect_ok.is_some();
        let expect = Expect::Exactly(expect_ok.filter(|_| legal).unwrap_or(Status::Error));
        self.check(
            "fmi2SetDebugLogging",
            legal,
            expect,
            code,
            self.logs(target),
        );
    }

    fn setup_experiment(&mut self, target: Target) {
        let start = (10.0 * self.rng.sym()).round() / 4.0;
        let (tolerance, stop, valid) = match self.rng.below(6) {
            0 => (Some(1e-6), Some(start + 5.0 + 20.0 * self.rng.unit()), true),
            1 => (None, Some(start + 0.05 + self.rng.unit()), true),
            2 => (None, Some(start - 1.0), false),
            3 => (Some(-1.0), None, false),
            4 => (None, Some(f64::INFINITY), false),
            _ => (None, None, true),
        };
        let start = if self.rng.chance(0.05) {
            f64::NAN
        } else {
            start
        };
        let valid = valid && start.is_finite();
        let flag = |o: Option<f64>| if o.is_some() { TRUE } else { FALSE };
        let c = self.component(target);
        // SAFETY: plain values.
        let code = unsafe {
            (self.api.setup_experiment)(
                c,
                flag(tolerance),
                tolerance.unwrap_or(0.0),
                start,
                flag(stop),
                stop.unwrap_or(0.0),
            )
        };
        let legal = valid && self.phase(target) == Some(Phase::Instantiated);
        if self.plain("fmi2SetupExperiment", target, legal, code)
            && let Some(s) = self.shadow(target)
        {
            s.start = start;
            s.stop = stop;
            s.time = start;
        }
    }

    fn enter_initialization_mode(&mut self, target: Target) {
        let c = self.component(target);
        // SAFETY: plain values.
        let code = unsafe { (self.api.enter_initialization_mode)(c) };
        let legal = self.phase(target) == Some(Phase::Instantiated);
        if self.plain("fmi2EnterInitializationMode", target, legal, code)
            && let Some(s) = self.shadow(target)
        {
            s.phase = Phase::Init;
            s.time = s.start;
        }
    }

    fn exit_initialization_mode(&mut self, target: Target) {
        let c = self.component(target);
        // SAFETY: plain values.
        let code = unsafe { (self.api.exit_initialization_mode)(c) };
        let legal = self.phase(target) == Some(Phase::Init);
        if self.model_call("fmi2ExitInitializationMode", target, legal, code) == Some(Status::Ok)
            && let Some(s) = self.shadow(target)
        {
            s.phase = Phase::StepComplete;
        }
    }

    fn terminate(&mut self, target: Target) {
        let c = self.component(target);
        // SAFETY: plain values.
        let code = unsafe { (self.api.terminate)(c) };
        let legal = matches!(
            self.phase(target),
            Some(Phase::StepComplete | Phase::StepFailed)
        );
        if self.plain("fmi2Terminate", target, legal, code)
            && let Some(s) = self.shadow(target)
        {
            s.phase = Phase::Terminated;
        }
    }

    fn reset(&mut self, target: Target) {
        let c = self.component(target);
        // SAFETY: plain values.
        let code = unsafe { (self.api.reset)(c) };
        let legal = self.phase(target).is_some();
        if self.model_call("fmi2Reset", target, legal, code) == Some(Status::Ok)
            && let Some(s) = self.shadow(target)
        {
            *s = Saved {
                phase: Phase::Instantiated,
                time: 0.0,
                start: 0.0,
                stop: None,
            };
        }
    }

    // ----- variables -----------------------------------------------------

    fn vrs_of(&self, keep: impl Fn(&Variable) -> bool) -> Vec<ValueReference> {
        self.table
            .iter()
            .filter(|v| keep(v))
            .map(|v| v.value_reference)
            .collect()
    }

    fn random_type(&mut self) -> VarType {
        [
            VarType::Real,
            VarType::Integer,
            VarType::Boolean,
            VarType::String,
        ][self.rng.below(4)]
    }

    /// A value reference list for type `ty`: valid picks from `pool`, or a
    /// damaged one (returns whether it is still valid).
    fn vr_list(&mut self, ty: VarType, pool: &[ValueReference]) -> (Vec<ValueReference>, bool) {
        let n = if pool.is_empty() {
            0
        } else {
            self.rng.below(4)
        };
        let mut vrs: Vec<ValueReference> = (0..n)
            .filter_map(|_| self.rng.pick(pool).copied())
            .collect();
        match self.rng.below(5) {
            0 => {
                let unknown = self.table.len() as u32 + self.rng.below(5) as u32;
                vrs.push(if self.rng.chance(0.5) {
                    unknown
                } else {
                    u32::MAX
                });
                (vrs, false)
            }
            1 => {
                let wrong = self.vrs_of(|v| v.var_type != ty);
                match self.rng.pick(&wrong) {
                    Some(&vr) => {
                        vrs.push(vr);
                        (vrs, false)
                    }
                    None => (vrs, true),
                }
            }
            _ => (vrs, true),
        }
    }

    fn get(&mut self, target: Target) {
        let ty = self.random_type();
        let pool = self.vrs_of(|v| v.var_type == ty);
        let (vrs, mut valid) = self.vr_list(ty, &pool);
        let n = vrs.len();
        let null_vr = n > 0 && self.rng.chance(0.05);
        let null_value = n > 0 && self.rng.chance(0.05);
        valid &= !(null_vr || null_value);
        let c = self.component(target);
        let vr_ptr = if null_vr { ptr::null() } else { vrs.as_ptr() };
        let mut reals = vec![0.0; n];
        let mut ints = vec![0; n];
        let mut strings = vec![ptr::null::<c_char>(); n];
        macro_rules! call {
            ($f:ident, $buf:ident) => {{
                let out = if null_value {
                    ptr::null_mut()
                } else {
                    $buf.as_mut_ptr()
                };
                // SAFETY: arrays are NULL or hold `n` elements.
                unsafe { (self.api.$f)(c, vr_ptr, n, out) }
            }};
        }
        let (name, code) = match ty {
            VarType::Real => ("fmi2GetReal", call!(get_real, reals)),
            VarType::Integer => ("fmi2GetInteger", call!(get_integer, ints)),
            VarType::Boolean => ("fmi2GetBoolean", call!(get_boolean, ints)),
            VarType::String => ("fmi2GetString", call!(get_string, strings)),
        };
        let phase = self.phase(target);
        let legal = valid && phase.is_some_and(|p| p != Phase::Instantiated);
        let expect = match (legal, phase) {
            (true, Some(Phase::Init)) if n > 0 => Expect::Model(OK_OR_ERROR),
            (true, _) => Expect::Exactly(Status::Ok),
            (false, _) => Expect::Exactly(Status::Error),
        };
        let observed = self.check(name, legal, expect, code, self.logs(target));
        if observed == Some(Status::Ok) && ty == VarType::String {
            for p in strings {
                // SAFETY: on success each element is a valid C string.
                let readable = !p.is_null() && unsafe { CStr::from_ptr(p) }.to_str().is_ok();
                if !readable {
                    self.report.violations.push(format!(
                        "call {}: fmi2GetString returned a bad string",
                        self.report.calls
                    ));
                }
            }
        }
        if legal
            && observed == Some(Status::Error)
            && let Some(s) = self.shadow(target)
        {
            s.phase = Phase::Error;
        }
    }

    fn legal_value(&mut self, var: &Variable) -> Start {
        let input = var.causality == Causality::Input;
        match var.start {
            Some(Start::Real(x)) if input => Start::Real(x + self.rng.sym() * x.abs().max(1.0)),
            Some(Start::Real(x)) => Start::Real(x * (1.0 + 0.01 * self.rng.sym())),
            Some(Start::Integer(i)) if input => {
                Start::Integer(i.saturating_add(self.rng.below(3) as i32 - 1))
            }
            Some(Start::Boolean(_)) if input => Start::Boolean(self.rng.chance(0.5)),
            Some(Start::String(_)) if input => Start::String(["a", "b", "%s%n"][self.rng.below(3)]),
            Some(start) => start,
            None => match var.var_type {
                VarType::Real => Start::Real(0.0),
                VarType::Integer => Start::Integer(0),
                VarType::Boolean => Start::Boolean(false),
                VarType::String => Start::String(""),
            },
        }
    }

    fn set(&mut self, target: Target) {
        let ty = self.random_type();
        let phase = self.phase(target);
        let settable_pool =
            self.vrs_of(|v| v.var_type == ty && phase.is_some_and(|p| settable(v, p)));
        let any_pool = self.vrs_of(|v| v.var_type == ty);
        let use_unsettable = self.rng.chance(0.15);
        let pool = if use_unsettable {
            &any_pool
        } else {
            &settable_pool
        };
        let (vrs, mut valid) = self.vr_list(ty, pool);
        valid &= vrs.iter().all(|&vr| {
            self.table
                .get(vr as usize)
                .is_some_and(|v| v.var_type == ty && phase.is_some_and(|p| settable(v, p)))
        });
        let n = vrs.len();
        let mut payload = match ty {
            VarType::Real => Payload::Real(Vec::new()),
            VarType::Integer => Payload::Integer(Vec::new()),
            VarType::Boolean => Payload::Boolean(Vec::new()),
            VarType::String => Payload::String(Vec::new(), false),
        };
        for &vr in &vrs {
            let value = match self.table.get(vr as usize) {
                Some(var) if var.var_type == ty => self.legal_value(var),
                _ => match ty {
                    VarType::Real => Start::Real(1.0),
                    VarType::Integer => Start::Integer(1),
                    VarType::Boolean => Start::Boolean(true),
                    VarType::String => Start::String("x"),
                },
            };
            match (&mut payload, value) {
                (Payload::Real(v), Start::Real(x)) => v.push(x),
                (Payload::Integer(v), Start::Integer(x)) => v.push(x),
                (Payload::Boolean(v), Start::Boolean(x)) => v.push(if x { TRUE } else { FALSE }),
                (Payload::String(v, _), Start::String(x)) => {
                    v.push(CString::new(x).unwrap_or_default())
                }
                _ => {}
            }
        }
        if n > 0 && self.rng.chance(0.1) {
            match &mut payload {
                Payload::Real(v) => {
                    v[0] = [f64::NAN, f64::INFINITY, f64::NEG_INFINITY][self.rng.below(3)];
                    valid = false;
                }
                Payload::String(_, null_element) => {
                    *null_element = true;
                    valid = false;
                }
                Payload::Integer(_) | Payload::Boolean(_) => {}
            }
        }
        let null_vr = n > 0 && self.rng.chance(0.05);
        let null_value = n > 0 && self.rng.chance(0.05);
        valid &= !(null_vr || null_value);
        let c = self.component(target);
        let vr_ptr = if null_vr { ptr::null() } else { vrs.as_ptr() };
        macro_rules! call {
            ($f:ident, $values:expr) => {{
                let values = $values;
                let p = if null_value {
                    ptr::null()
                } else {
                    values.as_ptr()
                };
                // SAFETY: arrays are NULL or hold `n` elements.
                unsafe { (self.api.$f)(c, vr_ptr, n, p) }
            }};
        }
        let (name, code) = match &payload {
            Payload::Real(v) => ("fmi2SetReal", call!(set_real, v)),
            Payload::Integer(v) => ("fmi2SetInteger", call!(set_integer, v)),
            Payload::Boolean(v) => ("fmi2SetBoolean", call!(set_boolean, v)),
            Payload::String(v, null_element) => {
                let mut ptrs: Vec<FmiString> = v.iter().map(|s| s.as_ptr()).collect();
                if *null_element && let Some(first) = ptrs.first_mut() {
                    *first = ptr::null();
                }
                ("fmi2SetString", call!(set_string, &ptrs))
            }
        };
        let legal = valid
            && matches!(
                phase,
                Some(Phase::Instantiated | Phase::Init | Phase::StepComplete)
            );
        self.plain(name, target, legal, code);
    }

    // ----- FMU states ----------------------------------------------------

    /// A state handle that is not one of `target`'s: dead, another live
    /// instance's, or random.
    fn foreign_state(&mut self, target: Target) -> FmuState {
        let own: Vec<usize> = match target {
            Target::Live(i) => self.live[i].states.iter().map(|(s, _)| s.addr()).collect(),
            Target::Bad(_) => Vec::new(),
        };
        let others: Vec<FmuState> = self
            .live
            .iter()
            .flat_map(|l| l.states.iter().map(|(s, _)| *s))
            .chain(self.dead_states.iter().copied())
            .filter(|s| !own.contains(&s.addr()))
            .collect();
        match self.rng.pick(&others) {
            Some(&s) if self.rng.chance(0.7) => s,
            _ => ptr::without_provenance_mut(1 + self.rng.below(1 << 20)),
        }
    }

    fn own_state(&mut self, target: Target) -> Option<(usize, FmuState, Saved)> {
        let Target::Live(i) = target else { return None };
        let states = &self.live[i].states;
        let k = self.rng.below(states.len());
        states.get(k).map(|&(s, saved)| (k, s, saved))
    }

    fn get_fmu_state(&mut self, target: Target) {
        let own = self.own_state(target);
        let (mut slot, overwrite, valid) = match self.rng.below(6) {
            0 => (self.foreign_state(target), None, false),
            1 | 2 if own.is_some() => {
                (own.map_or(ptr::null_mut(), |o| o.1), own.map(|o| o.0), true)
            }
            _ => (ptr::null_mut(), None, true),
        };
        let null_out = self.rng.chance(0.05);
        let c = self.component(target);
        let out: *mut FmuState = if null_out { ptr::null_mut() } else { &mut slot };
        // SAFETY: `out` is NULL or a valid in/out parameter.
        let code = unsafe { (self.api.get_fmu_state)(c, out) };
        let legal = valid && !null_out && self.phase(target).is_some();
        if self.plain("fmi2GetFMUstate", target, legal, code)
            && let Target::Live(i) = target
        {
            let saved = self.live[i].shadow;
            match overwrite {
                Some(k) => self.live[i].states[k] = (slot, saved),
                None => self.live[i].states.push((slot, saved)),
            }
        }
    }

    fn set_fmu_state(&mut self, target: Target) {
        let own = self.own_state(target);
        let (state, saved) = match own {
            Some((_, s, saved)) if self.rng.chance(0.7) => (s, Some(saved)),
            _ if self.rng.chance(0.2) => (ptr::null_mut(), None),
            _ => (self.foreign_state(target), None),
        };
        let c = self.component(target);
        // SAFETY: handles only.
        let code = unsafe { (self.api.set_fmu_state)(c, state) };
        let legal = saved.is_some();
        if self.model_call("fmi2SetFMUstate", target, legal, code) == Some(Status::Ok)
            && let (Some(s), Some(saved)) = (self.shadow(target), saved)
        {
            *s = saved;
        }
    }

    fn free_fmu_state(&mut self, target: Target) {
        let own = self.own_state(target);
        let (mut slot, free_index, valid) = match self.rng.below(5) {
            0 => (ptr::null_mut(), None, true),
            1 => (self.foreign_state(target), None, false),
            _ => match own {
                Some((k, s, _)) => (s, Some(k), true),
                None => (ptr::null_mut(), None, true),
            },
        };
        let null_arg = self.rng.chance(0.1);
        let c = self.component(target);
        let arg: *mut FmuState = if null_arg { ptr::null_mut() } else { &mut slot };
        // SAFETY: `arg` is NULL or a valid in/out parameter.
        let code = unsafe { (self.api.free_fmu_state)(c, arg) };
        let legal = (valid || null_arg) && self.phase(target).is_some();
        if self.plain("fmi2FreeFMUstate", target, legal, code)
            && !null_arg
            && let (Target::Live(i), Some(k)) = (target, free_index)
        {
            let (state, _) = self.live[i].states.swap_remove(k);
            self.dead_states.push(state);
            if !slot.is_null() {
                self.report
                    .violations
                    .push("fmi2FreeFMUstate did not set *FMUstate to NULL".into());
            }
        }
    }

    fn serialize(&mut self, target: Target) {
        let own = self.own_state(target);
        let (state, saved) = match own {
            Some((_, s, saved)) if self.rng.chance(0.85) => (s, Some(saved)),
            _ => (self.foreign_state(target), None),
        };
        let null_size = self.rng.chance(0.05);
        let mut size = 0usize;
        let size_ptr: *mut usize = if null_size {
            ptr::null_mut()
        } else {
            &mut size
        };
        let c = self.component(target);
        // SAFETY: `size_ptr` is NULL or valid.
        let code = unsafe { (self.api.serialized_fmu_state_size)(c, state, size_ptr) };
        let legal = saved.is_some() && !null_size;
        if !self.plain("fmi2SerializedFMUstateSize", target, legal, code) {
            return;
        }
        let wrong = self.rng.chance(0.15);
        let len = if wrong {
            size + 1 + self.rng.below(3)
        } else {
            size
        };
        let len = if wrong && self.rng.chance(0.5) {
            size.saturating_sub(1)
        } else {
            len
        };
        let mut bytes = vec![0u8; len];
        // SAFETY: `bytes` holds `len` bytes.
        let code = unsafe {
            (self.api.serialize_fmu_state)(c, state, bytes.as_mut_ptr().cast::<Byte>(), len)
        };
        let legal = legal && len == size;
        if self.plain("fmi2SerializeFMUstate", target, legal, code)
            && let Some(saved) = saved
        {
            self.blobs.push((bytes, saved));
            if self.blobs.len() > 16 {
                self.blobs.swap_remove(0);
            }
        }
    }

    fn deserialize(&mut self, target: Target) {
        let Some((bytes, saved)) = self.rng.pick(&self.blobs).cloned() else {
            return;
        };
        let mut bytes = bytes;
        let valid = match self.rng.below(6) {
            0 if !bytes.is_empty() => {
                let at = self.rng.below(bytes.len());
                bytes[at] ^= 1 << self.rng.below(8);
                false
            }
            1 => {
                bytes.truncate(self.rng.below(bytes.len()));
                false
            }
            _ => true,
        };
        let own = self.own_state(target);
        let (mut slot, overwrite) = match own {
            Some((k, s, _)) if self.rng.chance(0.3) => (s, Some(k)),
            _ => (ptr::null_mut(), None),
        };
        let null_out = self.rng.chance(0.05);
        let null_buffer = !bytes.is_empty() && self.rng.chance(0.05);
        let out: *mut FmuState = if null_out { ptr::null_mut() } else { &mut slot };
        let buffer: *const Byte = if null_buffer {
            ptr::null()
        } else {
            bytes.as_ptr().cast()
        };
        let c = self.component(target);
        // SAFETY: `buffer` is NULL or holds `len` bytes, `out` NULL or valid.
        let code = unsafe { (self.api.deserialize_fmu_state)(c, buffer, bytes.len(), out) };
        let legal = valid && !null_out && !null_buffer && self.phase(target).is_some();
        if self.plain("fmi2DeSerializeFMUstate", target, legal, code)
            && let Target::Live(i) = target
        {
            match overwrite {
                Some(k) => self.live[i].states[k] = (slot, saved),
                None => self.live[i].states.push((slot, saved)),
            }
        }
    }

    // ----- stepping and status -------------------------------------------

    fn unsupported(&mut self, target: Target) {
        let c = self.component(target);
        let vr = [0u32];
        let mut real = [0.0f64];
        let order = [1];
        let (name, code) = match self.rng.below(4) {
            // SAFETY: arrays hold one element each.
            0 => ("fmi2GetDirectionalDerivative", unsafe {
                (self.api.get_directional_derivative)(
                    c,
                    vr.as_ptr(),
                    1,
                    vr.as_ptr(),
                    1,
                    [1.0].as_ptr(),
                    real.as_mut_ptr(),
                )
            }),
            // SAFETY: as above.
            1 => ("fmi2SetRealInputDerivatives", unsafe {
                (self.api.set_real_input_derivatives)(
                    c,
                    vr.as_ptr(),
                    1,
                    order.as_ptr(),
                    [1.0].as_ptr(),
                )
            }),
            // SAFETY: as above.
            2 => ("fmi2GetRealOutputDerivatives", unsafe {
                (self.api.get_real_output_derivatives)(
                    c,
                    vr.as_ptr(),
                    1,
                    order.as_ptr(),
                    real.as_mut_ptr(),
                )
            }),
            // SAFETY: handle only.
            _ => ("fmi2CancelStep", unsafe { (self.api.cancel_step)(c) }),
        };
        self.plain(name, target, false, code);
    }

    fn do_step(&mut self, target: Target) {
        let shadow = match target {
            Target::Live(i) => self.live[i].shadow,
            Target::Bad(_) => Saved {
                phase: Phase::Error,
                time: 0.0,
                start: 0.0,
                stop: None,
            },
        };
        let time = shadow.time;
        let room = shadow.stop.map_or(f64::INFINITY, |s| s - time);
        let h = (1e-3 + 0.05 * self.rng.unit()).min(room);
        let (t, h) = match self.rng.below(10) {
            0 => (time + 1.0, h),
            1 => (f64::NAN, h),
            2 => (time, 0.0),
            3 => (time, -h),
            4 => (time, [f64::NAN, f64::INFINITY][self.rng.below(2)]),
            5 if shadow.stop.is_some() => (time, room + 0.5),
            _ => (time, h),
        };
        let valid = t.is_finite()
            && close(t, time)
            && h.is_finite()
            && h > 0.0
            && shadow
                .stop
                .is_none_or(|stop| t + h <= stop || close(t + h, stop));
        let c = self.component(target);
        let no_set_prior = if self.rng.chance(0.5) { TRUE } else { FALSE };
        // SAFETY: plain values.
        let code = unsafe { (self.api.do_step)(c, t, h, no_set_prior) };
        let legal = valid && self.phase(target) == Some(Phase::StepComplete);
        let expect = if legal {
            Expect::Model(STEP_OUTCOMES)
        } else {
            Expect::Exactly(Status::Error)
        };
        let observed = self.check("fmi2DoStep", legal, expect, code, self.logs(target));
        if !legal {
            return;
        }
        let mut reached = f64::NAN;
        if observed == Some(Status::Discard) {
            // SAFETY: `reached` is a valid out-parameter.
            unsafe { (self.api.get_real_status)(c, 2, &mut reached) };
            self.log.take();
        }
        if let Some(s) = self.shadow(target) {
            match observed {
                Some(Status::Ok) => s.time = t + h,
                Some(Status::Discard) => {
                    s.phase = Phase::StepFailed;
                    s.time = reached;
                }
                _ => s.phase = Phase::Error,
            }
        }
    }

    fn status_query(&mut self, target: Target) {
        let kind: c_int = if self.rng.chance(0.1) {
            [7, -1][self.rng.below(2)]
        } else {
            self.rng.below(4) as c_int
        };
        let null_value = self.rng.chance(0.05);
        let c = self.component(target);
        let mut int_value: c_int = -5;
        let mut real_value = f64::NAN;
        let mut string_value: FmiString = ptr::null();
        let which = self.rng.below(5);
        macro_rules! call {
            ($f:ident, $v:expr) => {{
                let p = if null_value { ptr::null_mut() } else { $v };
                // SAFETY: `p` is NULL or a valid out-parameter.
                unsafe { (self.api.$f)(c, kind, p) }
            }};
        }
        let (name, code, answered_kind) = match which {
            0 => ("fmi2GetStatus", call!(get_status, &mut int_value), None),
            1 => (
                "fmi2GetRealStatus",
                call!(get_real_status, &mut real_value),
                Some(2),
            ),
            2 => (
                "fmi2GetIntegerStatus",
                call!(get_integer_status, &mut int_value),
                None,
            ),
            3 => (
                "fmi2GetBooleanStatus",
                call!(get_boolean_status, &mut int_value),
                Some(3),
            ),
            _ => (
                "fmi2GetStringStatus",
                call!(get_string_status, &mut string_value),
                None,
            ),
        };
        let phase = self.phase(target);
        let legal = !null_value
            && (0..4).contains(&kind)
            && matches!(
                phase,
                Some(Phase::StepComplete | Phase::StepFailed | Phase::Terminated)
            );
        let expect = match (legal, answered_kind == Some(kind)) {
            (false, _) => Status::Error,
            (true, true) => Status::Ok,
            (true, false) => Status::Discard,
        };
        let observed = self.check(
            name,
            legal,
            Expect::Exactly(expect),
            code,
            self.logs(target),
        );
        if observed == Some(Status::Ok)
            && let Target::Live(i) = target
        {
            let shadow = self.live[i].shadow;
            let right = match which {
                1 => real_value.to_bits() == shadow.time.to_bits(),
                _ => (int_value == TRUE) == (shadow.phase == Phase::StepFailed),
            };
            if !right {
                self.report.violations.push(format!(
                    "call {}: {name} answered {real_value}/{int_value} for {shadow:?}",
                    self.report.calls
                ));
            }
        }
    }
}
