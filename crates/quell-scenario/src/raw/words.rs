//! The words of the file format: how each closed choice is spelled in a scenario file, and for
//! each kind-tagged table (`[[loads]]`, `[[joints]]`, `[damping]`, a load's `time`) which keys
//! each `kind` takes.
//! The choices are the model's own types (`quell_fem::spec::Edge`, `SupportKind`, `JointKind`,
//! `quell_fem::piezo::Role`, `Side`); this module only spells them, once: parsing, the error
//! messages' lists of accepted spellings and serialisation all read [`Word`].

use quell_fem::piezo::{Role, Side};
use quell_fem::spec::{Edge, JointKind, SupportKind};

use crate::model::{Damping, InitialCondition, LoadKind, PatchElectrode, RayleighSplit, TimeFunction};

/// A closed set of values with one spelling each in a scenario file.
pub(crate) trait Word: Copy + 'static {
    /// Every value, in the order messages list them.
    const ALL: &'static [Self];

    /// The spelling in a scenario file.
    fn word(self) -> &'static str;

    /// Older spellings still read, each with the value it means (none unless a word was
    /// renamed); files are written with [`Word::word`], and messages list only those.
    const ALIASES: &'static [(&'static str, Self)] = &[];

    /// The value spelled `name` (or an alias of it), if any.
    fn from_word(name: &str) -> Option<Self> {
        Self::ALL.iter().copied().find(|w| w.word() == name).or_else(|| {
            Self::ALIASES
                .iter()
                .find(|(alias, _)| *alias == name)
                .map(|&(_, w)| w)
        })
    }

    /// Every spelling, in the order of [`Word::ALL`].
    fn words() -> Vec<&'static str> {
        Self::ALL.iter().map(|w| w.word()).collect()
    }
}

impl Word for Edge {
    const ALL: &'static [Self] = &[Edge::XMin, Edge::XMax, Edge::YMin, Edge::YMax];
    fn word(self) -> &'static str {
        match self {
            Edge::XMin => "x-min",
            Edge::XMax => "x-max",
            Edge::YMin => "y-min",
            Edge::YMax => "y-max",
        }
    }
}

impl Word for SupportKind {
    const ALL: &'static [Self] = &[SupportKind::Clamped];
    fn word(self) -> &'static str {
        match self {
            SupportKind::Clamped => "clamped",
        }
    }
}

impl Word for Role {
    const ALL: &'static [Self] = &[Role::Actuator, Role::Sensor, Role::Exciter];
    /// `disturbance`, the exciter's name before the two were made one.
    const ALIASES: &'static [(&'static str, Self)] = &[("disturbance", Role::Exciter)];
    fn word(self) -> &'static str {
        match self {
            Role::Actuator => "actuator",
            Role::Sensor => "sensor",
            Role::Exciter => "exciter",
        }
    }
}

impl Word for Side {
    const ALL: &'static [Self] = &[Side::Top, Side::Bottom];
    fn word(self) -> &'static str {
        self.name()
    }
}

impl Word for RayleighSplit {
    const ALL: &'static [Self] = &[RayleighSplit::MassAndStiffness, RayleighSplit::Stiffness];
    fn word(self) -> &'static str {
        match self {
            RayleighSplit::MassAndStiffness => "mass-and-stiffness",
            RayleighSplit::Stiffness => "stiffness",
        }
    }
}

/// The `kind` of a kind-tagged table: its spelling and every key a table of that kind takes.
pub(crate) trait Tag: Word {
    /// What the tables are, plural, for messages (`loads`).
    const ITEMS: &'static str;

    /// Every key a table of this kind takes.
    fn keys(self) -> &'static [&'static str];
}

/// The `kind` of a `[[loads]]` item: the mechanical [`LoadKind`]s, then `voltage`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum LoadTag {
    PointForce,
    EdgeForce,
    EdgeMoment,
    Gravity,
    Voltage,
}

impl Word for LoadTag {
    const ALL: &'static [Self] = &[
        LoadTag::PointForce,
        LoadTag::EdgeForce,
        LoadTag::EdgeMoment,
        LoadTag::Gravity,
        LoadTag::Voltage,
    ];
    fn word(self) -> &'static str {
        match self {
            LoadTag::PointForce => "point-force",
            LoadTag::EdgeForce => "edge-force",
            LoadTag::EdgeMoment => "edge-moment",
            LoadTag::Gravity => "gravity",
            LoadTag::Voltage => "voltage",
        }
    }
}

impl LoadTag {
    /// The tag of a mechanical load.
    pub fn of(kind: &LoadKind) -> Self {
        match kind {
            LoadKind::PointForce { .. } => LoadTag::PointForce,
            LoadKind::EdgeForce { .. } => LoadTag::EdgeForce,
            LoadKind::EdgeMoment { .. } => LoadTag::EdgeMoment,
            LoadKind::Gravity { .. } => LoadTag::Gravity,
        }
    }
}

impl Tag for LoadTag {
    const ITEMS: &'static str = "loads";
    fn keys(self) -> &'static [&'static str] {
        match self {
            LoadTag::PointForce => &["kind", "label", "panel", "at_m", "force_n", "time"],
            LoadTag::EdgeForce => &["kind", "label", "panel", "edge", "force_n", "time"],
            LoadTag::EdgeMoment => &["kind", "label", "panel", "edge", "moment_n_m", "time"],
            LoadTag::Gravity => &["kind", "label", "acceleration_m_s2", "time"],
            LoadTag::Voltage => &["kind", "label", "patch", "volts", "time"],
        }
    }
}

/// The `kind` of a `[[joints]]` item.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum JointTag {
    Hinge,
    Rigid,
    Spherical,
}

impl Word for JointTag {
    const ALL: &'static [Self] = &[JointTag::Hinge, JointTag::Rigid, JointTag::Spherical];
    fn word(self) -> &'static str {
        match self {
            JointTag::Hinge => "hinge",
            JointTag::Rigid => "rigid",
            JointTag::Spherical => "spherical",
        }
    }
}

impl JointTag {
    /// The tag of a joint kind.
    pub fn of(kind: &JointKind) -> Self {
        match kind {
            JointKind::Hinge { .. } => JointTag::Hinge,
            JointKind::Rigid => JointTag::Rigid,
            JointKind::Spherical => JointTag::Spherical,
        }
    }
}

impl Tag for JointTag {
    const ITEMS: &'static str = "joints";
    fn keys(self) -> &'static [&'static str] {
        match self {
            JointTag::Hinge => &[
                "name",
                "kind",
                "panels",
                "at_m",
                "mass_kg",
                "stiffness_n_m_per_rad",
                "damping_n_m_s_per_rad",
                "axis",
            ],
            JointTag::Rigid | JointTag::Spherical => &["name", "kind", "panels", "at_m", "mass_kg"],
        }
    }
}

/// The `kind` of `[damping]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum DampingTag {
    Rayleigh,
    Modal,
    None,
}

impl Word for DampingTag {
    const ALL: &'static [Self] = &[DampingTag::Rayleigh, DampingTag::Modal, DampingTag::None];
    fn word(self) -> &'static str {
        match self {
            DampingTag::Rayleigh => "rayleigh",
            DampingTag::Modal => "modal",
            DampingTag::None => "none",
        }
    }
}

impl DampingTag {
    /// The tag of a damping.
    pub fn of(damping: &Damping) -> Self {
        match damping {
            Damping::None => DampingTag::None,
            Damping::RayleighRatio { .. } | Damping::RayleighCoefficients { .. } => DampingTag::Rayleigh,
            Damping::Modal { .. } => DampingTag::Modal,
        }
    }
}

impl Tag for DampingTag {
    const ITEMS: &'static str = "damping";
    fn keys(self) -> &'static [&'static str] {
        match self {
            DampingTag::Rayleigh => &["kind", "zeta", "frequency_hz", "split", "alpha_per_s", "beta_s"],
            DampingTag::Modal => &["kind", "zeta", "zeta_per_mode"],
            DampingTag::None => &["kind"],
        }
    }
}

/// The `kind` of a load's `time` table, in the order of `quell_fem`'s own spellings
/// ([`TimeFunction::NAMES`], which it reads).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum TimeTag {
    Constant,
    Step,
    Sine,
    Table,
}

impl Word for TimeTag {
    const ALL: &'static [Self] = &[TimeTag::Constant, TimeTag::Step, TimeTag::Sine, TimeTag::Table];
    fn word(self) -> &'static str {
        TimeFunction::NAMES[self as usize]
    }
}

impl TimeTag {
    /// The tag of a time function.
    pub fn of(function: &TimeFunction) -> Self {
        match function {
            TimeFunction::Constant => TimeTag::Constant,
            TimeFunction::Step { .. } => TimeTag::Step,
            TimeFunction::Sine { .. } => TimeTag::Sine,
            TimeFunction::Table { .. } => TimeTag::Table,
        }
    }
}

impl Tag for TimeTag {
    const ITEMS: &'static str = "time functions";
    fn keys(self) -> &'static [&'static str] {
        match self {
            TimeTag::Constant => &["kind"],
            TimeTag::Step => &["kind", "start_s"],
            TimeTag::Sine => &["kind", "frequency_hz", "phase_deg", "start_s"],
            TimeTag::Table => &["kind", "t_s", "factor"],
        }
    }
}

/// The `electrode` of a custom patch.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum ElectrodeTag {
    Interdigitated,
    ThroughThickness,
}

impl Word for ElectrodeTag {
    const ALL: &'static [Self] = &[ElectrodeTag::Interdigitated, ElectrodeTag::ThroughThickness];
    fn word(self) -> &'static str {
        match self {
            ElectrodeTag::Interdigitated => "interdigitated",
            ElectrodeTag::ThroughThickness => "through-thickness",
        }
    }
}

impl ElectrodeTag {
    /// The tag of a custom patch's electrodes.
    pub fn of(electrode: &PatchElectrode) -> Self {
        match electrode {
            PatchElectrode::Interdigitated { .. } => ElectrodeTag::Interdigitated,
            PatchElectrode::ThroughThickness { .. } => ElectrodeTag::ThroughThickness,
        }
    }
}

/// The `initial` condition of `[simulation]`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum InitialTag {
    Rest,
    Release,
    Mode,
}

impl Word for InitialTag {
    const ALL: &'static [Self] = &[InitialTag::Rest, InitialTag::Release, InitialTag::Mode];
    fn word(self) -> &'static str {
        match self {
            InitialTag::Rest => "rest",
            InitialTag::Release => "release",
            InitialTag::Mode => "mode",
        }
    }
}

impl InitialTag {
    /// The tag of an initial condition.
    pub fn of(initial: &InitialCondition) -> Self {
        match initial {
            InitialCondition::Rest => InitialTag::Rest,
            InitialCondition::Release => InitialTag::Release,
            InitialCondition::Mode { .. } => InitialTag::Mode,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every value spells differently and reads back from its spelling.
    fn round_trip<W: Word + PartialEq + std::fmt::Debug>() {
        for &w in W::ALL {
            assert_eq!(W::from_word(w.word()), Some(w));
        }
        let mut words = W::words();
        words.sort_unstable();
        words.dedup();
        assert_eq!(words.len(), W::ALL.len());
        for (alias, w) in W::ALIASES {
            assert!(!words.contains(alias), "alias {alias:?} is also a word");
            assert!(W::ALL.contains(w));
        }
    }

    #[test]
    fn every_word_reads_back() {
        round_trip::<Edge>();
        round_trip::<SupportKind>();
        round_trip::<Role>();
        round_trip::<Side>();
        round_trip::<RayleighSplit>();
        round_trip::<LoadTag>();
        round_trip::<JointTag>();
        round_trip::<DampingTag>();
        round_trip::<TimeTag>();
        round_trip::<ElectrodeTag>();
        round_trip::<InitialTag>();
    }

    /// `$ty`'s variants, named once: an exhaustive `match` over them (so a variant added to
    /// the type does not compile until it is named here) and the same names checked to be in
    /// `ALL` and to read back from their spelling. `ALL` is kept by hand; this is what keeps it
    /// complete.
    macro_rules! all_listed {
        ($ty:ty: $($variant:path),+ $(,)?) => {{
            let _exhaustive = |w: $ty| match w {
                $($variant => ()),+
            };
            for w in [$($variant),+] {
                assert!(<$ty as Word>::ALL.contains(&w), "{w:?} is missing from ALL");
                assert_eq!(<$ty as Word>::from_word(w.word()), Some(w));
            }
        }};
    }

    #[test]
    fn all_lists_every_edge() {
        all_listed!(Edge: Edge::XMin, Edge::XMax, Edge::YMin, Edge::YMax);
    }

    #[test]
    fn all_lists_every_support_kind() {
        all_listed!(SupportKind: SupportKind::Clamped);
    }

    #[test]
    fn all_lists_every_role() {
        all_listed!(Role: Role::Actuator, Role::Sensor, Role::Exciter);
    }

    #[test]
    fn all_lists_every_side() {
        all_listed!(Side: Side::Top, Side::Bottom);
    }

    #[test]
    fn all_lists_every_rayleigh_split() {
        all_listed!(RayleighSplit: RayleighSplit::MassAndStiffness, RayleighSplit::Stiffness);
    }

    #[test]
    fn all_lists_every_load_tag() {
        all_listed!(
            LoadTag: LoadTag::PointForce,
            LoadTag::EdgeForce,
            LoadTag::EdgeMoment,
            LoadTag::Gravity,
            LoadTag::Voltage,
        );
    }

    #[test]
    fn all_lists_every_joint_tag() {
        all_listed!(JointTag: JointTag::Hinge, JointTag::Rigid, JointTag::Spherical);
    }

    #[test]
    fn all_lists_every_damping_tag() {
        all_listed!(DampingTag: DampingTag::Rayleigh, DampingTag::Modal, DampingTag::None);
    }

    #[test]
    fn all_lists_every_time_tag() {
        all_listed!(TimeTag: TimeTag::Constant, TimeTag::Step, TimeTag::Sine, TimeTag::Table);
    }

    #[test]
    fn all_lists_every_electrode_tag() {
        all_listed!(ElectrodeTag: ElectrodeTag::Interdigitated, ElectrodeTag::ThroughThickness);
    }

    #[test]
    fn all_lists_every_initial_tag() {
        all_listed!(InitialTag: InitialTag::Rest, InitialTag::Release, InitialTag::Mode);
    }

    #[test]
    fn the_exciter_reads_from_its_older_name_and_messages_list_the_new_one() {
        assert_eq!(Role::from_word("disturbance"), Some(Role::Exciter));
        assert_eq!(Role::words(), ["actuator", "sensor", "exciter"]);
    }

    #[test]
    fn time_tags_spell_as_the_model() {
        let each = [
            TimeFunction::Constant,
            TimeFunction::Step { start_s: 0.0 },
            TimeFunction::Sine {
                frequency_hz: 1.0,
                phase_deg: 0.0,
                start_s: 0.0,
            },
            TimeFunction::Table {
                t_s: vec![0.0, 1.0],
                factor: vec![1.0, 1.0],
            },
        ];
        assert_eq!(each.len(), TimeTag::ALL.len());
        for f in &each {
            assert_eq!(TimeTag::of(f).word(), f.as_str());
        }
    }
}
