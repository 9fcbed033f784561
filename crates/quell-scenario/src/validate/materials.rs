//! `[[materials]]`: exactly one elastic form (isotropic or orthotropic), positive moduli and
//! density, an admissible Poisson ratio, unique names.

use super::Checker;
use crate::error::{Problem, ScenarioError, number};
use crate::model::{Elasticity, Material};
use crate::raw::RawMaterial;

const ISOTROPIC_KEYS: [&str; 2] = ["youngs_modulus_pa", "poisson_ratio"];
const ORTHOTROPIC_KEYS: [&str; 4] = ["e1_pa", "e2_pa", "nu12", "g12_pa"];
const FORMS_HINT: &str = "give youngs_modulus_pa and poisson_ratio (isotropic) or e1_pa, \
                          e2_pa, nu12 and g12_pa (orthotropic)";

pub(super) fn materials(c: &Checker<'_>, raw: Vec<RawMaterial>) -> Result<Vec<Material>, ScenarioError> {
    let mut out: Vec<Material> = Vec::with_capacity(raw.len());
    for (i, m) in raw.into_iter().enumerate() {
        let base = format!("materials[{i}]");
        c.item_name("materials", i, &m.name, out.iter().map(|m| m.name.as_str()))?;
        let density_kg_m3 = c.positive(&format!("{base}.density_kg_m3"), m.density_kg_m3)?;
        let elasticity = elasticity(c, &base, &m)?;
        out.push(Material {
            name: m.name,
            density_kg_m3,
            elasticity,
        });
    }
    Ok(out)
}

fn elasticity(c: &Checker<'_>, base: &str, m: &RawMaterial) -> Result<Elasticity, ScenarioError> {
    let iso = [m.youngs_modulus_pa, m.poisson_ratio];
    let ortho = [m.e1_pa, m.e2_pa, m.nu12, m.g12_pa];
    let first_iso = first_present(&ISOTROPIC_KEYS, &iso);
    let first_ortho = first_present(&ORTHOTROPIC_KEYS, &ortho);
    match (first_iso, first_ortho) {
        (Some((iso_key, _)), Some((ortho_key, value))) => Err(c.invalid(
            &format!("{base}.{ortho_key}"),
            number(value),
            Problem::MixedForms { other_key: iso_key },
        )),
        (None, None) => Err(c.missing(
            base,
            ISOTROPIC_KEYS[0],
            Some(format!("a material needs an elastic law: {FORMS_HINT}")),
        )),
        (Some(_), None) => {
            let [e, nu] = require_all(c, base, &ISOTROPIC_KEYS, iso)?;
            isotropic(c, base, e, nu)
        }
        (None, Some(_)) => {
            let [e1, e2, nu12, g12] = require_all(c, base, &ORTHOTROPIC_KEYS, ortho)?;
            orthotropic(c, base, e1, e2, nu12, g12)
        }
    }
}

fn isotropic(c: &Checker<'_>, base: &str, e: f64, nu: f64) -> Result<Elasticity, ScenarioError> {
    let youngs_modulus_pa = c.positive(&format!("{base}.youngs_modulus_pa"), e)?;
    let nu_path = format!("{base}.poisson_ratio");
    let poisson_ratio = c.finite(&nu_path, nu)?;
    if !(-1.0 < poisson_ratio && poisson_ratio < 0.5) {
        return Err(c.invalid(&nu_path, number(nu), Problem::PoissonRatioOutOfRange));
    }
    Ok(Elasticity::Isotropic {
        youngs_modulus_pa,
        poisson_ratio,
    })
}

fn orthotropic(
    c: &Checker<'_>,
    base: &str,
    e1: f64,
    e2: f64,
    nu12: f64,
    g12: f64,
) -> Result<Elasticity, ScenarioError> {
    let e1_pa = c.positive(&format!("{base}.e1_pa"), e1)?;
    let e2_pa = c.positive(&format!("{base}.e2_pa"), e2)?;
    let g12_pa = c.positive(&format!("{base}.g12_pa"), g12)?;
    let nu_path = format!("{base}.nu12");
    let nu12 = c.finite(&nu_path, nu12)?;
    // Plane-stress orthotropic compliance is positive definite iff E1, E2, G12 > 0 and
    // 1 − ν12·ν21 > 0, with the reciprocity ν21/E2 = ν12/E1.
    let nu21 = nu12 * e2_pa / e1_pa;
    if 1.0 - nu12 * nu21 <= 0.0 {
        return Err(c.invalid(&nu_path, number(nu12), Problem::NotPositiveDefinite { nu21 }));
    }
    Ok(Elasticity::Orthotropic {
        e1_pa,
        e2_pa,
        nu12,
        g12_pa,
    })
}

/// The first key of a form that is present, with its value.
fn first_present(keys: &[&'static str], values: &[Option<f64>]) -> Option<(&'static str, f64)> {
    keys.iter().zip(values).find_map(|(&k, v)| v.map(|v| (k, v)))
}

/// Every value of a form, or the first missing key.
fn require_all<const N: usize>(
    c: &Checker<'_>,
    base: &str,
    keys: &[&str; N],
    values: [Option<f64>; N],
) -> Result<[f64; N], ScenarioError> {
    let mut out = [0.0; N];
    for ((slot, value), key) in out.iter_mut().zip(values).zip(keys) {
        *slot = value.ok_or_else(|| c.missing(base, key, Some(FORMS_HINT.to_owned())))?;
    }
    Ok(out)
}
