//! The scenario error: one structured variant per kind of failure, each naming the origin (file
//! name), the key path (`panels[0].thickness_m`), the value where there is one and the source
//! line where it is known, e.g. `scenario.toml: panels[0].thickness_m = -0.01: must be positive
//! (line 12)`.

use std::fmt;

/// Why a scenario was rejected.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum ScenarioError {
    /// The text is not valid TOML.
    #[error("{origin}: invalid TOML: {message}{}", at(*.line))]
    Syntax {
        /// File name used in messages.
        origin: String,
        /// The TOML parser's description.
        message: String,
        /// 1-based source line.
        line: Option<usize>,
    },
    /// `schema_version` is not one this reader understands.
    #[error(
        "{origin}: schema_version = {found}: unsupported, this version of quell reads \
         schema_version = {}{}",
        crate::SCHEMA_VERSION,
        at(*.line)
    )]
    UnsupportedSchemaVersion {
        /// File name used in messages.
        origin: String,
        /// The version found.
        found: i64,
        /// 1-based source line.
        line: Option<usize>,
    },
    /// A key the schema does not have.
    #[error("{origin}: {path}: unknown key{}{}", expected_list(.expected), at(*.line))]
    UnknownKey {
        /// File name used in messages.
        origin: String,
        /// Full path of the key, e.g. `panels[0].thikness_m`.
        path: String,
        /// The keys allowed in that table.
        expected: Vec<String>,
        /// 1-based source line of the key.
        line: Option<usize>,
    },
    /// A required key is absent.
    #[error("{origin}: {path}: required key is missing{}{}", hint_text(.hint), at(*.line))]
    MissingKey {
        /// Full path of the missing key, e.g. `panels[0].thickness_m`.
        path: String,
        /// File name used in messages.
        origin: String,
        /// What would be accepted, when there is more than one way.
        hint: Option<String>,
        /// 1-based source line of the table that lacks the key.
        line: Option<usize>,
    },
    /// A value of the wrong TOML type or shape (string for a number, 2 items for 3).
    #[error("{origin}: {path}: {message}{}", at(*.line))]
    WrongType {
        /// File name used in messages.
        origin: String,
        /// Full path of the value.
        path: String,
        /// What was found and what was expected.
        message: String,
        /// 1-based source line.
        line: Option<usize>,
    },
    /// A well-typed value that breaks a rule of the schema.
    #[error("{origin}: {path} = {value}: {problem}{}", at(*.line))]
    Invalid {
        /// File name used in messages.
        origin: String,
        /// Full path of the value.
        path: String,
        /// The value as written in TOML.
        value: String,
        /// The rule it breaks (boxed to keep the error small).
        problem: Box<Problem>,
        /// 1-based source line of the key.
        line: Option<usize>,
    },
    /// The scenario has no `[[panels]]`.
    #[error("{origin}: no [[panels]]: a scenario needs at least one panel")]
    NoPanels {
        /// File name used in messages.
        origin: String,
    },
}

/// The rule a value breaks.
#[derive(Debug, Clone, PartialEq)]
pub enum Problem {
    /// NaN or infinite.
    NotFinite,
    /// Zero or negative where only positive values make sense.
    NotPositive,
    /// An empty name.
    Empty,
    /// A count (modes, load steps, elements) of zero.
    Zero,
    /// More elements along one side than allowed.
    TooMany {
        /// The largest accepted count.
        max: usize,
    },
    /// An isotropic Poisson ratio outside (−1, 0.5).
    PoissonRatioOutOfRange,
    /// Orthotropic constants whose stiffness is not positive definite: 1 − ν12·ν21 ≤ 0.
    NotPositiveDefinite {
        /// ν21 = ν12·E2/E1.
        nu21: f64,
    },
    /// Keys of the isotropic and orthotropic forms mixed in one material.
    MixedForms {
        /// A key of the other form that is also present.
        other_key: &'static str,
    },
    /// A name not in a closed list (edge, support kind, load kind).
    UnknownChoice {
        /// The accepted spellings.
        expected: Vec<&'static str>,
    },
    /// A reference to a material that does not exist.
    UnknownMaterial {
        /// The materials that exist.
        known: Vec<String>,
    },
    /// A reference to a panel that does not exist.
    UnknownPanel {
        /// The panels that exist.
        known: Vec<String>,
    },
    /// A name already used by an earlier item.
    Duplicate {
        /// Path of the first use.
        first: String,
    },
    /// A point outside [0, length] × [0, width] (with [`crate::POINT_TOLERANCE_M`]).
    OutsidePanel {
        /// The panel's name.
        panel: String,
        /// Its length \[m\].
        length_m: f64,
        /// Its width \[m\].
        width_m: f64,
    },
    /// An axis vector whose length is not 1 (within [`crate::AXIS_TOLERANCE`]).
    NotUnit {
        /// Its Euclidean length.
        norm: f64,
    },
    /// `y_axis` not orthogonal to `x_axis` (within [`crate::AXIS_TOLERANCE`]).
    NotOrthogonal {
        /// The dot product x_axis · y_axis.
        dot: f64,
    },
    /// A key that the item's `kind` does not take.
    NotForKind {
        /// The item's kind.
        kind: &'static str,
        /// What the items are, plural (`loads`, `joints`, `time functions`).
        item: &'static str,
        /// The keys that kind takes.
        allowed: &'static [&'static str],
    },
    /// A negative value where only zero or positive values make sense.
    Negative,
    /// A value outside an interval.
    OutOfRange {
        /// Lower end.
        min: f64,
        /// Upper end.
        max: f64,
        /// Whether the ends belong to the interval.
        closed: bool,
    },
    /// A value in the wrong order with another value, e.g. `dt_s` above `duration_s`.
    NotInOrder {
        /// What the value must be: `less than`, `at most`, `at least`.
        relation: &'static str,
        /// Path of the other value.
        other_key: String,
        /// The other value as TOML writes it.
        other: String,
    },
    /// A key that is only meaningful together with another setting.
    OnlyWith {
        /// That setting, e.g. `kind = "custom"`.
        condition: &'static str,
    },
    /// Two keys of mutually exclusive forms given together.
    ExclusiveKeys {
        /// A key of the other form that is also present.
        other_key: &'static str,
        /// What would be accepted.
        hint: &'static str,
    },
    /// A reference to a patch that does not exist.
    UnknownPatch {
        /// The patches that exist.
        known: Vec<String>,
    },
    /// A voltage load on a sensor patch.
    SensorDriven {
        /// The patch's name.
        patch: String,
    },
    /// A voltage that leaves its patch's window at some time.
    OutsideVoltageWindow {
        /// The patch's name.
        patch: String,
        /// The voltage reached outside the window \[V\].
        reached_v: f64,
        /// The window [min, max] \[V\].
        window_v: [f64; 2],
    },
    /// A list with the wrong number of items.
    WrongCount {
        /// The number required.
        expected: usize,
        /// The number found.
        found: usize,
        /// What the items are (`panels for a hinge joint`).
        what: &'static str,
    },
    /// A list with too few items.
    TooFew {
        /// The smallest accepted number.
        min: usize,
    },
    /// A list that is not strictly increasing.
    NotIncreasing {
        /// The first item not greater than the one before it.
        index: usize,
    },
    /// A joint of two panels that names one panel twice.
    SamePanel {
        /// The panel's name.
        panel: String,
    },
    /// A study setting that breaks a rule of the rig, the plant, the tuner or the protocol
    /// (the rule is stated by the component that owns it).
    Setting {
        /// What is required.
        reason: String,
    },
    /// The points of a joint that do not coincide in space.
    PointsApart {
        /// Their distance in space \[m\].
        distance_m: f64,
    },
}

impl fmt::Display for Problem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Problem::NotFinite => write!(f, "must be a finite number"),
            Problem::NotPositive => write!(f, "must be positive"),
            Problem::Empty => write!(f, "must not be empty"),
            Problem::Zero => write!(f, "must be at least 1"),
            Problem::TooMany { max } => write!(f, "must be at most {max}"),
            Problem::PoissonRatioOutOfRange => {
                write!(f, "must lie strictly between -1 and 0.5")
            }
            Problem::NotPositiveDefinite { nu21 } => write!(
                f,
                "1 - nu12*nu21 must be positive, with nu21 = nu12*e2_pa/e1_pa = {}",
                number(*nu21)
            ),
            Problem::MixedForms { other_key } => write!(
                f,
                "cannot be combined with {other_key}: give either youngs_modulus_pa and \
                 poisson_ratio (isotropic) or e1_pa, e2_pa, nu12 and g12_pa (orthotropic)"
            ),
            Problem::UnknownChoice { expected } => {
                write!(f, "must be one of {}", quoted(expected.iter()))
            }
            Problem::UnknownMaterial { known } => {
                write!(f, "no such material; materials: {}", quoted(known.iter()))
            }
            Problem::UnknownPanel { known } => {
                write!(f, "no such panel; panels: {}", quoted(known.iter()))
            }
            Problem::Duplicate { first } => write!(f, "duplicate name, first used at {first}"),
            Problem::OutsidePanel {
                panel,
                length_m,
                width_m,
            } => write!(
                f,
                "outside panel \"{panel}\", whose points lie in [0, {}] x [0, {}] m",
                number(*length_m),
                number(*width_m)
            ),
            Problem::NotUnit { norm } => {
                write!(f, "must be a unit vector, its length is {}", number(*norm))
            }
            Problem::NotOrthogonal { dot } => write!(
                f,
                "must be orthogonal to x_axis, their dot product is {}",
                number(*dot)
            ),
            Problem::NotForKind { kind, item, allowed } => {
                write!(f, "not a key of {kind} {item}, which take {}", allowed.join(", "))
            }
            Problem::Negative => write!(f, "must not be negative"),
            Problem::OutOfRange { min, max, closed } => {
                if *closed {
                    write!(f, "must lie in [{}, {}]", number(*min), number(*max))
                } else {
                    write!(
                        f,
                        "must lie strictly between {} and {}",
                        number(*min),
                        number(*max)
                    )
                }
            }
            Problem::NotInOrder {
                relation,
                other_key,
                other,
            } => write!(f, "must be {relation} {other_key} = {other}"),
            Problem::OnlyWith { condition } => write!(f, "only allowed with {condition}"),
            Problem::ExclusiveKeys { other_key, hint } => {
                write!(f, "cannot be combined with {other_key}: {hint}")
            }
            Problem::UnknownPatch { known } => {
                write!(f, "no such patch; patches: {}", quoted(known.iter()))
            }
            Problem::SensorDriven { patch } => write!(
                f,
                "patch \"{patch}\" is a sensor; sensors are read out, not driven"
            ),
            Problem::OutsideVoltageWindow {
                patch,
                reached_v,
                window_v,
            } => write!(
                f,
                "the voltage reaches {} V, outside the window [{}, {}] V of patch \"{patch}\"",
                number(*reached_v),
                number(window_v[0]),
                number(window_v[1])
            ),
            Problem::WrongCount {
                expected,
                found,
                what,
            } => write!(f, "must list {expected} {what}, found {found}"),
            Problem::TooFew { min } => write!(f, "must have at least {min} items"),
            Problem::NotIncreasing { index } => write!(
                f,
                "must be strictly increasing, item {index} is not greater than item {}",
                index - 1
            ),
            Problem::SamePanel { panel } => write!(
                f,
                "joins panel \"{panel}\" to itself; the two points must be on different panels"
            ),
            Problem::Setting { reason } => write!(f, "{reason}"),
            Problem::PointsApart { distance_m } => write!(
                f,
                "the joint's points are {} m apart in space; they must coincide within {} m",
                number(*distance_m),
                number(crate::JOINT_TOLERANCE_M)
            ),
        }
    }
}

/// A number as TOML writes it (`nan`, `inf`, `-0.01`, `210000000000.0`).
pub(super) fn number(x: f64) -> String {
    if x.is_nan() {
        "nan".to_owned()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.to_owned()
    } else {
        format!("{x:?}")
    }
}

/// An array of numbers as TOML writes it.
pub(super) fn numbers(xs: &[f64]) -> String {
    let items: Vec<String> = xs.iter().map(|&x| number(x)).collect();
    format!("[{}]", items.join(", "))
}

/// A string as TOML writes it (double-quoted).
pub(super) fn string(s: &str) -> String {
    format!("{s:?}")
}

fn quoted<S: AsRef<str>>(items: impl Iterator<Item = S>) -> String {
    let items: Vec<String> = items.map(|s| string(s.as_ref())).collect();
    if items.is_empty() {
        "(none)".to_owned()
    } else {
        items.join(", ")
    }
}

fn at(line: Option<usize>) -> String {
    line.map(|l| format!(" (line {l})")).unwrap_or_default()
}

fn expected_list(expected: &[String]) -> String {
    if expected.is_empty() {
        String::new()
    } else {
        format!("; expected one of {}", expected.join(", "))
    }
}

fn hint_text(hint: &Option<String>) -> String {
    hint.as_ref().map(|h| format!(": {h}")).unwrap_or_default()
}
