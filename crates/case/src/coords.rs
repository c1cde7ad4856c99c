//! A point or vector of a case file in two or three dimensions: `[x, y]` or `[x, y, z]`. A case
//! says its dimension by the length of `domain.min`; every coordinate of the case then has that
//! length (the validation names any that does not).

use airwater_core::Real;
use serde::de::{self, Deserializer, SeqAccess, Visitor};
use serde::ser::{SerializeSeq, Serializer};
use serde::{Deserialize, Serialize};
use std::fmt;
use std::ops::Deref;

/// Two or three coordinates \[m, m/s or m/s²\]; as a slice of its length (`p[0]`, `p.len()`).
#[derive(Clone, Copy, PartialEq)]
pub struct Coords {
    v: [Real; 3],
    len: usize,
}

impl Coords {
    /// The first two coordinates.
    pub fn xy(&self) -> [Real; 2] {
        [self.v[0], self.v[1]]
    }

    /// All three coordinates (z = 0 for a 2D point).
    pub fn xyz(&self) -> [Real; 3] {
        self.v
    }

    /// The same point with coordinate `i` set to `x`.
    pub fn with(mut self, i: usize, x: Real) -> Self {
        self.v[i] = x;
        self
    }
}

impl Deref for Coords {
    type Target = [Real];
    fn deref(&self) -> &[Real] {
        &self.v[..self.len]
    }
}

impl AsRef<[Real]> for Coords {
    fn as_ref(&self) -> &[Real] {
        self
    }
}

impl fmt::Debug for Coords {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        fmt::Debug::fmt(&**self, f)
    }
}

impl From<[Real; 2]> for Coords {
    fn from(p: [Real; 2]) -> Self {
        Self {
            v: [p[0], p[1], 0.0],
            len: 2,
        }
    }
}

impl From<[Real; 3]> for Coords {
    fn from(v: [Real; 3]) -> Self {
        Self { v, len: 3 }
    }
}

impl Serialize for Coords {
    fn serialize<S: Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        let mut seq = s.serialize_seq(Some(self.len))?;
        for x in self.iter() {
            seq.serialize_element(x)?;
        }
        seq.end()
    }
}

impl<'de> Deserialize<'de> for Coords {
    fn deserialize<D: Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct Numbers;
        impl<'de> Visitor<'de> for Numbers {
            type Value = Coords;
            fn expecting(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
                f.write_str("an array of 2 numbers (2D) or 3 (3D)")
            }
            fn visit_seq<A: SeqAccess<'de>>(self, mut seq: A) -> Result<Coords, A::Error> {
                let mut v = [0.0; 3];
                let mut len = 0;
                while let Some(x) = seq.next_element::<Real>()? {
                    if len == 3 {
                        return Err(de::Error::invalid_length(4, &self));
                    }
                    v[len] = x;
                    len += 1;
                }
                if len < 2 {
                    return Err(de::Error::invalid_length(len, &self));
                }
                Ok(Coords { v, len })
            }
        }
        d.deserialize_seq(Numbers)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Debug, Deserialize, Serialize)]
    struct P {
        p: Coords,
    }

    #[test]
    fn two_or_three_numbers_and_nothing_else() {
        let two: P = toml::from_str("p = [1.0, 2]").unwrap();
        assert_eq!(&*two.p, &[1.0, 2.0]);
        assert_eq!(toml::to_string(&two).unwrap().trim(), "p = [1.0, 2.0]");
        let three: P = toml::from_str("p = [1, 2, 3.5]").unwrap();
        assert_eq!(three.p.xyz(), [1.0, 2.0, 3.5]);
        for bad in ["p = [1.0]", "p = [1, 2, 3, 4]", "p = 1.0", "p = [\"a\", 1]"] {
            let e = toml::from_str::<P>(bad).unwrap_err().to_string();
            assert!(
                e.contains("an array of 2 numbers (2D) or 3 (3D)") || e.contains("invalid type"),
                "{bad}: {e}"
            );
        }
    }
}
