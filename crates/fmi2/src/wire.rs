//! C representation of each FMI scalar type, so that one generic
//! implementation serves `fmi2GetReal`/`Integer`/`Boolean`/`String` and the
//! four setters.

use std::borrow::Cow;
use std::ffi::{CStr, c_char};

use crate::types::{Boolean, FALSE, Integer, Real, TRUE};
use crate::values::{CText, Value};
use crate::variables::VarType;

mod sealed {
    pub trait Sealed {}
}

/// Marker of one FMI scalar type at the C boundary.
pub trait Wire: sealed::Sealed + 'static {
    /// The FMI type.
    const TYPE: VarType;
    /// Element type of the C `value[]` arrays.
    type Raw: Copy;
    /// A checked, converted input element.
    type In<'a>: Copy;
    /// C representation of a stored value (`None` if the slot has another type).
    fn read(value: &Value) -> Option<Self::Raw>;
    /// Converts and checks the importer's input array (e.g. rejects NaN).
    ///
    /// # Safety
    /// For strings, every non-NULL element must point to a NUL-terminated
    /// string that stays valid for `'a`.
    unsafe fn accept<'a>(raw: &'a [Self::Raw]) -> Result<Cow<'a, [Self::In<'a>]>, String>;
    /// The stored form of a checked input.
    fn store(input: Self::In<'_>) -> Value;
}

/// `fmi2Real`.
pub enum RealWire {}
/// `fmi2Integer`.
pub enum IntegerWire {}
/// `fmi2Boolean`.
pub enum BooleanWire {}
/// `fmi2String`.
pub enum StringWire {}

impl sealed::Sealed for RealWire {}
impl sealed::Sealed for IntegerWire {}
impl sealed::Sealed for BooleanWire {}
impl sealed::Sealed for StringWire {}

impl Wire for RealWire {
    const TYPE: VarType = VarType::Real;
    type Raw = Real;
    type In<'a> = Real;
    fn read(value: &Value) -> Option<Real> {
        match value {
            Value::Real(x) => Some(*x),
            _ => None,
        }
    }
    unsafe fn accept<'a>(raw: &'a [Real]) -> Result<Cow<'a, [Real]>, String> {
        match raw.iter().position(|x| !x.is_finite()) {
            Some(i) => Err(format!("value[{i}] = {} is not a finite number", raw[i])),
            None => Ok(Cow::Borrowed(raw)),
        }
    }
    fn store(input: Real) -> Value {
        Value::Real(input)
    }
}

impl Wire for IntegerWire {
    const TYPE: VarType = VarType::Integer;
    type Raw = Integer;
    type In<'a> = Integer;
    fn read(value: &Value) -> Option<Integer> {
        match value {
            Value::Integer(x) => Some(*x),
            _ => None,
        }
    }
    unsafe fn accept<'a>(raw: &'a [Integer]) -> Result<Cow<'a, [Integer]>, String> {
        Ok(Cow::Borrowed(raw))
    }
    fn store(input: Integer) -> Value {
        Value::Integer(input)
    }
}

impl Wire for BooleanWire {
    const TYPE: VarType = VarType::Boolean;
    type Raw = Boolean;
    type In<'a> = Boolean;
    fn read(value: &Value) -> Option<Boolean> {
        match value {
            Value::Boolean(b) => Some(if *b { TRUE } else { FALSE }),
            _ => None,
        }
    }
    /// Any non-zero value is true, as in C.
    unsafe fn accept<'a>(raw: &'a [Boolean]) -> Result<Cow<'a, [Boolean]>, String> {
        Ok(Cow::Borrowed(raw))
    }
    fn store(input: Boolean) -> Value {
        Value::Boolean(input != FALSE)
    }
}

impl Wire for StringWire {
    const TYPE: VarType = VarType::String;
    type Raw = *const c_char;
    type In<'a> = &'a str;
    fn read(value: &Value) -> Option<*const c_char> {
        match value {
            Value::String(s) => Some(s.as_ptr()),
            _ => None,
        }
    }
    unsafe fn accept<'a>(raw: &'a [*const c_char]) -> Result<Cow<'a, [&'a str]>, String> {
        raw.iter()
            .enumerate()
            .map(|(i, &p)| {
                if p.is_null() {
                    return Err(format!("value[{i}] is NULL"));
                }
                // SAFETY: non-NULL and NUL-terminated for 'a by this
                // function's contract.
                let c = unsafe { CStr::from_ptr(p) };
                c.to_str()
                    .map_err(|_| format!("value[{i}] is not valid UTF-8"))
            })
            .collect::<Result<Vec<_>, _>>()
            .map(Cow::Owned)
    }
    fn store(input: &str) -> Value {
        Value::String(CText::new(input))
    }
}
