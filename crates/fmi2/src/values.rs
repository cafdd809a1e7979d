//! The value store shared by the layer and the model.
//!
//! The layer owns one [`Values`] per instance: `fmi2Set*` writes into it
//! (after all checks), `fmi2Get*` reads from it, and the model reads its
//! inputs and parameters and writes its outputs through typed handles. The
//! store is part of every FMU state snapshot, so restoring a state restores
//! inputs, parameters and outputs exactly.

use std::cell::Cell;
use std::ffi::c_char;

use serde::{Deserialize, Deserializer, Serialize, Serializer};

use crate::variables::{Start, Var, VarType, Variable};

/// UTF-8 text stored with a trailing NUL, so `fmi2GetString` can hand out a
/// pointer without allocating, while the model sees a plain `&str`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CText(String);

impl CText {
    /// Stores `text`; interior NUL characters (which a C string cannot
    /// carry) are removed.
    pub fn new(text: &str) -> Self {
        let mut s: String = text.chars().filter(|&c| c != '\0').collect();
        s.push('\0');
        Self(s)
    }

    /// The text without the terminator.
    pub fn as_str(&self) -> &str {
        self.0.strip_suffix('\0').unwrap_or(&self.0)
    }

    /// NUL-terminated pointer, valid while `self` is neither changed nor dropped.
    pub fn as_ptr(&self) -> *const c_char {
        self.0.as_ptr().cast()
    }
}

impl Serialize for CText {
    fn serialize<S: Serializer>(&self, serializer: S) -> Result<S::Ok, S::Error> {
        serializer.serialize_str(self.as_str())
    }
}

impl<'de> Deserialize<'de> for CText {
    fn deserialize<D: Deserializer<'de>>(deserializer: D) -> Result<Self, D::Error> {
        String::deserialize(deserializer).map(|s| Self::new(&s))
    }
}

/// The current value of one variable.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Value {
    /// Real value.
    Real(f64),
    /// Integer value.
    Integer(i32),
    /// Boolean value.
    Boolean(bool),
    /// String value.
    String(CText),
}

impl Value {
    /// The type of the value.
    pub fn var_type(&self) -> VarType {
        match self {
            Self::Real(_) => VarType::Real,
            Self::Integer(_) => VarType::Integer,
            Self::Boolean(_) => VarType::Boolean,
            Self::String(_) => VarType::String,
        }
    }

    fn initial(var: &Variable) -> Self {
        match (var.start, var.var_type) {
            (Some(Start::Real(x)), _) => Self::Real(x),
            (Some(Start::Integer(x)), _) => Self::Integer(x),
            (Some(Start::Boolean(x)), _) => Self::Boolean(x),
            (Some(Start::String(x)), _) => Self::String(CText::new(x)),
            (None, VarType::Real) => Self::Real(0.0),
            (None, VarType::Integer) => Self::Integer(0),
            (None, VarType::Boolean) => Self::Boolean(false),
            (None, VarType::String) => Self::String(CText::new("")),
        }
    }
}

mod sealed {
    pub trait Sealed {}
    impl Sealed for f64 {}
    impl Sealed for i32 {}
    impl Sealed for bool {}
    impl Sealed for String {}
}

/// Rust value types that can live in the store (`f64`, `i32`, `bool`,
/// `String`); `Ref` is what reading returns (`&str` for strings).
pub trait Scalar: sealed::Sealed + 'static {
    /// The FMI type.
    const TYPE: VarType;
    /// Borrowed form returned by [`Values::get`].
    type Ref<'a>;
    /// Reads a slot of the right type.
    fn view(value: &Value) -> Option<Self::Ref<'_>>;
    /// Returned when a handle does not fit the table (a model bug, reported
    /// as an FMI error by the layer instead of a panic).
    fn fallback<'a>() -> Self::Ref<'a>;
    /// Wraps a new value.
    fn wrap(self) -> Value;
}

macro_rules! copy_scalar {
    ($t:ty, $variant:ident) => {
        impl Scalar for $t {
            const TYPE: VarType = VarType::$variant;
            type Ref<'a> = $t;
            fn view(value: &Value) -> Option<$t> {
                match value {
                    Value::$variant(x) => Some(*x),
                    _ => None,
                }
            }
            fn fallback<'a>() -> Self::Ref<'a> {
                <$t>::default()
            }
            fn wrap(self) -> Value {
                Value::$variant(self)
            }
        }
    };
}

copy_scalar!(f64, Real);
copy_scalar!(i32, Integer);
copy_scalar!(bool, Boolean);

impl Scalar for String {
    const TYPE: VarType = VarType::String;
    type Ref<'a> = &'a str;
    fn view(value: &Value) -> Option<&str> {
        match value {
            Value::String(s) => Some(s.as_str()),
            _ => None,
        }
    }
    fn fallback<'a>() -> &'a str {
        ""
    }
    fn wrap(self) -> Value {
        Value::String(CText::new(&self))
    }
}

/// Values of all variables of one instance, indexed by value reference.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct Values {
    slots: Vec<Value>,
    /// First access through a handle that does not fit the table, as
    /// (value reference, type the model asked for). Not part of snapshots.
    #[serde(skip)]
    misuse: Cell<Option<(u32, VarType)>>,
}

impl Values {
    /// The store as after `fmi2Instantiate`/`fmi2Reset`: start values, and
    /// zero/false/"" where the table has none.
    pub fn new(table: &[Variable]) -> Self {
        Self {
            slots: table.iter().map(Value::initial).collect(),
            misuse: Cell::new(None),
        }
    }

    /// Current value of `var`.
    ///
    /// A handle that does not belong to this table (unknown reference or
    /// other type) returns zero/false/"" and makes the current FMI call fail
    /// with a message naming the handle.
    pub fn get<T: Scalar>(&self, var: Var<T>) -> T::Ref<'_> {
        match self.slot(var.value_reference()).and_then(T::view) {
            Some(x) => x,
            None => {
                self.note_misuse(var.value_reference(), T::TYPE);
                T::fallback()
            }
        }
    }

    /// Writes `var` (misfitting handles are reported like in [`Self::get`]).
    pub fn set<T: Scalar>(&mut self, var: Var<T>, value: impl Into<T>) {
        let vr = var.value_reference();
        match self.slots.get_mut(vr as usize) {
            Some(slot) if slot.var_type() == T::TYPE => *slot = value.into().wrap(),
            _ => self.note_misuse(vr, T::TYPE),
        }
    }

    /// The slot of value reference `vr`.
    pub fn slot(&self, vr: u32) -> Option<&Value> {
        self.slots.get(vr as usize)
    }

    pub(crate) fn replace(&mut self, vr: u32, value: Value) {
        if let Some(slot) = self.slots.get_mut(vr as usize) {
            *slot = value;
        }
    }

    /// Whether the store has exactly the slots and types of `table` (checked
    /// on deserialized states before they are accepted).
    pub(crate) fn fits(&self, table: &[Variable]) -> bool {
        self.slots.len() == table.len()
            && self
                .slots
                .iter()
                .zip(table)
                .all(|(s, v)| s.var_type() == v.var_type)
    }

    fn note_misuse(&self, vr: u32, ty: VarType) {
        if self.misuse.get().is_none() {
            self.misuse.set(Some((vr, ty)));
        }
    }

    /// Takes the recorded handle misuse as an error message.
    pub(crate) fn take_misuse(&mut self) -> Result<(), String> {
        match self.misuse.take() {
            None => Ok(()),
            Some((vr, ty)) => Err(format!(
                "model code used a {} handle with value reference {vr}, which is not a {} variable of this FMU",
                ty.name(),
                ty.name()
            )),
        }
    }

    /// Bitwise equality (Reals compared by bit pattern), for tests of exact
    /// state restoration.
    pub fn bit_eq(&self, other: &Self) -> bool {
        self.slots.len() == other.slots.len()
            && self
                .slots
                .iter()
                .zip(&other.slots)
                .all(|(a, b)| match (a, b) {
                    (Value::Real(x), Value::Real(y)) => x.to_bits() == y.to_bits(),
                    _ => a == b,
                })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::variables::{RealVar, StringVar, entry, real, string};

    #[test]
    fn typed_access_and_misuse() {
        let table = [
            entry(real("x").parameter().start(2.5), RealVar::new(0)),
            entry(string("s").parameter().start("a\0b"), StringVar::new(1)),
        ];
        let mut v = Values::new(&table);
        assert_eq!(v.get(RealVar::new(0)), 2.5);
        assert_eq!(v.get(StringVar::new(1)), "ab");
        v.set(StringVar::new(1), "zz");
        assert_eq!(v.get(StringVar::new(1)), "zz");
        assert_eq!(v.take_misuse(), Ok(()));
        assert_eq!(v.get(RealVar::new(1)), 0.0);
        v.set(RealVar::new(9), 1.0);
        let msg = v.take_misuse().unwrap_err();
        assert!(msg.contains("value reference 1"), "{msg}");
        assert_eq!(v.take_misuse(), Ok(()));
        assert!(v.fits(&table));
    }

    #[test]
    fn ctext_is_nul_terminated() {
        let t = CText::new("abc");
        // SAFETY: `as_ptr` points to the NUL-terminated buffer owned by `t`.
        let c = unsafe { std::ffi::CStr::from_ptr(t.as_ptr()) };
        assert_eq!(c.to_str(), Ok("abc"));
    }
}
