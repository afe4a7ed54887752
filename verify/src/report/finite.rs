//! A serde serializer that visits a value only to find non-finite floats.
//!
//! `serde_json` turns NaN and ±inf into `null` silently, and so does
//! `serde_json::to_value`. Running this checker first lets the report refuse
//! such a value with the JSON path of the first offending number.

use serde::ser::{self, Serialize};

/// The first non-finite number found: its JSON path and value.
#[derive(Debug)]
pub(crate) struct Found {
    pub path: String,
    pub value: f64,
}

#[derive(Debug)]
pub(crate) enum CheckError {
    NonFinite(Found),
    Custom(String),
}

impl std::fmt::Display for CheckError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            CheckError::NonFinite(x) => write!(f, "{} at {}", x.value, x.path),
            CheckError::Custom(m) => f.write_str(m),
        }
    }
}

impl std::error::Error for CheckError {}

impl ser::Error for CheckError {
    fn custom<T: std::fmt::Display>(msg: T) -> Self {
        CheckError::Custom(msg.to_string())
    }
}

/// Returns the path and value of the first non-finite float in `value`,
/// `Ok(None)` if every float is finite, `Err(message)` if it cannot be
/// serialized at all.
pub(crate) fn first_non_finite<T: Serialize + ?Sized>(value: &T) -> Result<Option<Found>, String> {
    match value.serialize(Checker {
        path: String::new(),
    }) {
        Ok(()) => Ok(None),
        Err(CheckError::NonFinite(f)) => Ok(Some(f)),
        Err(CheckError::Custom(m)) => Err(m),
    }
}

struct Checker {
    path: String,
}

struct Compound {
    path: String,
    index: usize,
    key: String,
}

impl Compound {
    fn child(&mut self) -> Checker {
        let path = format!("{}[{}]", self.path, self.index);
        self.index += 1;
        Checker { path }
    }
    fn field(&self, key: &str) -> Checker {
        Checker {
            path: format!("{}.{}", self.path, key),
        }
    }
}

fn float(path: String, v: f64) -> Result<(), CheckError> {
    if v.is_finite() {
        Ok(())
    } else {
        let path = if path.is_empty() { ".".into() } else { path };
        Err(CheckError::NonFinite(Found { path, value: v }))
    }
}

macro_rules! ok_prim {
    ($($f:ident: $t:ty),*) => {
        $(fn $f(self, _v: $t) -> Result<(), CheckError> { Ok(()) })*
    };
}

impl ser::Serializer for Checker {
    type Ok = ();
    type Error = CheckError;
    type SerializeSeq = Compound;
    type SerializeTuple = Compound;
    type SerializeTupleStruct = Compound;
    type SerializeTupleVariant = Compound;
    type SerializeMap = Compound;
    type SerializeStruct = Compound;
    type SerializeStructVariant = Compound;

    ok_prim!(serialize_bool: bool, serialize_i8: i8, serialize_i16: i16, serialize_i32: i32,
        serialize_i64: i64, serialize_i128: i128, serialize_u8: u8, serialize_u16: u16,
        serialize_u32: u32, serialize_u64: u64, serialize_u128: u128, serialize_char: char,
        serialize_str: &str, serialize_bytes: &[u8], serialize_unit_struct: &'static str);

    fn serialize_f32(self, v: f32) -> Result<(), CheckError> {
        float(self.path, f64::from(v))
    }
    fn serialize_f64(self, v: f64) -> Result<(), CheckError> {
        float(self.path, v)
    }
    fn serialize_none(self) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_some<T: Serialize + ?Sized>(self, v: &T) -> Result<(), CheckError> {
        v.serialize(self)
    }
    fn serialize_unit(self) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_unit_variant(
        self,
        _: &'static str,
        _: u32,
        _: &'static str,
    ) -> Result<(), CheckError> {
        Ok(())
    }
    fn serialize_newtype_struct<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        v: &T,
    ) -> Result<(), CheckError> {
        v.serialize(self)
    }
    fn serialize_newtype_variant<T: Serialize + ?Sized>(
        self,
        _: &'static str,
        _: u32,
        variant: &'static str,
        v: &T,
    ) -> Result<(), CheckError> {
        v.serialize(Checker {
            path: format!("{}.{}", self.path, variant),
        })
    }
    fn serialize_seq(self, _: Option<usize>) -> Result<Compound, CheckError> {
        Ok(self.compound())
    }
    fn serialize_tuple(self, _: usize) -> Result<Compound, CheckError> {
        Ok(self.compound())
    }
    fn serialize_tuple_struct(self, _: &'static str, _: usize) -> Result<Compound, CheckError> {
        Ok(self.compound())
    }
    fn serialize_tuple_variant(
        self,
        _: &'static str,
        _: u32,
        v: &'static str,
        _: usize,
    ) -> Result<Compound, CheckError> {
        Ok(Checker {
            path: format!("{}.{}", self.path, v),
        }
        .compound())
    }
    fn serialize_map(self, _: Option<usize>) -> Result<Compound, CheckError> {
        Ok(self.compound())
    }
    fn serialize_struct(self, _: &'static str, _: usize) -> Result<Compound, CheckError> {
        Ok(self.compound())
    }
    fn serialize_struct_variant(
        self,
        _: &'static str,
        _: u32,
        v: &'static str,
        _: usize,
    ) -> Result<Compound, CheckError> {
        Ok(Checker {
            path: format!("{}.{}", self.path, v),
        }
        .compound())
    }
}

impl Checker {
    fn compound(self) -> Compound {
        Compound {
            path: self.path,
            index: 0,
            key: String::new(),
        }
    }
}

macro_rules! seq_like {
    ($($tr:ident :: $m:ident),*) => {$(
        impl ser::$tr for Compound {
            type Ok = ();
            type Error = CheckError;
            fn $m<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), CheckError> {
                v.serialize(self.child())
            }
            fn end(self) -> Result<(), CheckError> {
                Ok(())
            }
        }
    )*};
}
seq_like!(
    SerializeSeq::serialize_element,
    SerializeTuple::serialize_element,
    SerializeTupleStruct::serialize_field,
    SerializeTupleVariant::serialize_field
);

macro_rules! struct_like {
    ($($tr:ident),*) => {$(
        impl ser::$tr for Compound {
            type Ok = ();
            type Error = CheckError;
            fn serialize_field<T: Serialize + ?Sized>(&mut self, key: &'static str, v: &T) -> Result<(), CheckError> {
                v.serialize(self.field(key))
            }
            fn end(self) -> Result<(), CheckError> {
                Ok(())
            }
        }
    )*};
}
struct_like!(SerializeStruct, SerializeStructVariant);

impl ser::SerializeMap for Compound {
    type Ok = ();
    type Error = CheckError;
    fn serialize_key<T: Serialize + ?Sized>(&mut self, key: &T) -> Result<(), CheckError> {
        // Map keys are names (strings) in every report; a float key is checked too.
        key.serialize(Checker {
            path: format!("{}.<key>", self.path),
        })?;
        self.key = serde_json::to_string(key).unwrap_or_else(|_| "?".into());
        Ok(())
    }
    fn serialize_value<T: Serialize + ?Sized>(&mut self, v: &T) -> Result<(), CheckError> {
        let key = self.key.trim_matches('"').to_string();
        v.serialize(self.field(&key))
    }
    fn end(self) -> Result<(), CheckError> {
        Ok(())
    }
}
