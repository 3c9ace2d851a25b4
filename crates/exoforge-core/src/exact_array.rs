//! Fixed-length number arrays in configuration files, exactly: serde's `[f64; N]` reads the
//! first N elements of a TOML array and drops the rest without a word (`com_m = [0, 0, 0.1,
//! 99]` would load as `[0, 0, 0.1]`), so every such key goes through these functions, which
//! refuse any other length with the length found and the one allowed.
//!
//! Use: `#[serde(deserialize_with = "crate::exact_array::array")]` on `[f64; N]`,
//! `option` on `Option<[f64; N]>` (with `default`), `option_map` on `Option<BTreeMap<String, [f64; N]>>`.

use serde::de::{Deserializer, Error};
use serde::Deserialize;
use std::collections::BTreeMap;

/// `values` as `[f64; N]`, or an error naming the length found and `N`.
fn exact<E: Error, const N: usize>(values: Vec<f64>) -> Result<[f64; N], E> {
    let found = values.len();
    values
        .try_into()
        .map_err(|_| E::invalid_length(found, &format!("an array of exactly {N} numbers").as_str()))
}

/// A `[f64; N]` of exactly N numbers.
pub fn array<'de, D: Deserializer<'de>, const N: usize>(d: D) -> Result<[f64; N], D::Error> {
    exact(Vec::<f64>::deserialize(d)?)
}

/// An optional `[f64; N]` of exactly N numbers.
pub fn option<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<[f64; N]>, D::Error> {
    Option::<Vec<f64>>::deserialize(d)?.map(exact).transpose()
}

/// An optional table of `[f64; N]`, each of exactly N numbers.
pub fn option_map<'de, D: Deserializer<'de>, const N: usize>(
    d: D,
) -> Result<Option<BTreeMap<String, [f64; N]>>, D::Error> {
    Option::<BTreeMap<String, Vec<f64>>>::deserialize(d)?
        .map(|m| {
            m.into_iter()
                .map(|(k, v)| exact(v).map(|a| (k, a)))
                .collect()
        })
        .transpose()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Deserialize, Debug)]
    struct Row {
        #[serde(deserialize_with = "array")]
        point_m: [f64; 3],
        #[serde(default, deserialize_with = "option")]
        range_rad: Option<[f64; 2]>,
        #[serde(default, deserialize_with = "option_map")]
        limits: Option<BTreeMap<String, [f64; 2]>>,
    }

    #[test]
    fn only_the_exact_length_loads() {
        let ok: Row = toml::from_str(
            "point_m = [1, 2.5, 3]\nrange_rad = [-1, 1]\nlimits = { knee = [0, 2] }",
        )
        .unwrap();
        assert_eq!(ok.point_m, [1.0, 2.5, 3.0]);
        assert_eq!(ok.range_rad, Some([-1.0, 1.0]));
        assert_eq!(ok.limits.unwrap()["knee"], [0.0, 2.0]);
        let absent: Row = toml::from_str("point_m = [0, 0, 0]").unwrap();
        assert_eq!((absent.range_rad, absent.limits), (None, None));
        for (text, found) in [
            ("point_m = [1, 2, 3, 4]", "4"),
            ("point_m = [1, 2]", "2"),
            ("point_m = [0, 0, 0]\nrange_rad = [1, 2, 3]", "3"),
            ("point_m = [0, 0, 0]\nlimits = { hip = [1] }", "1"),
        ] {
            let e = toml::from_str::<Row>(text).unwrap_err().to_string();
            assert!(
                e.contains(&format!("invalid length {found}")),
                "{text}: {e}"
            );
            assert!(e.contains("exactly"), "{e}");
        }
        // serde's own [f64; 3] drops the extra element: the reason for this module.
        #[derive(Deserialize)]
        struct Plain {
            #[allow(dead_code)]
            p: [f64; 3],
        }
        assert!(toml::from_str::<Plain>("p = [1, 2, 3, 4]").is_ok());
    }
}
