//! WGSL sources of the stages (one file per stage under `pipeline/shaders/`),
//! assembled into the three shader modules the pipeline builds, with a tiny
//! `#ifdef NAME` / `#ifndef` / `#else` / `#endif` preprocessor for the
//! adapter-dependent variants.

use std::collections::BTreeSet;

const COMMON: &str = include_str!("../../shaders/common.wgsl");
const INSTANCE: &str = include_str!("../../shaders/instance.wgsl");
const COLOUR: &str = include_str!("../../shaders/colour.wgsl");
const BEZIER: &str = include_str!("../../shaders/bezier.wgsl");
const SUBDIV: &str = include_str!("../../shaders/subdiv.wgsl");
const BEZIER_NET: &str = include_str!("../../shaders/bezier_net.wgsl");
const QUADRIC: &str = include_str!("../../shaders/quadric.wgsl");
const BOUND: &str = include_str!("../../shaders/bound.wgsl");
const SHADE: &str = include_str!("../../shaders/shade.wgsl");
const SAMPLE: &str = include_str!("../../shaders/sample.wgsl");
const QUEUE: &str = include_str!("../../shaders/queue.wgsl");
const SPLIT: &str = include_str!("../../shaders/split.wgsl");
const DICE: &str = include_str!("../../shaders/dice.wgsl");
const INIT: &str = include_str!("../../shaders/init.wgsl");
const MEGAKERNEL: &str = include_str!("../../shaders/megakernel.wgsl");
const MULTIPASS: &str = include_str!("../../shaders/multipass.wgsl");
const COMPOSITE: &str = include_str!("../../shaders/composite.wgsl");
const SOLID: &str = include_str!("../../shaders/solid.wgsl");
/// What the pipeline provides to RSL shaders (with `RSL`).
pub const RSL_GLUE: &str = include_str!("../../shaders/rsl_glue.wgsl");

/// The shader modules the pipeline builds.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ModuleKind {
    /// Entry points `megakernel` and `init_frame`.
    Megakernel,
    /// Entry points `prepare`, `split_level`, `dice16_level`, `dice8_level`,
    /// `dice4_level` (and `init_frame`).
    Multipass,
    /// Entry point `composite`.
    Composite,
    /// Entry point `resolve_solids` (constructive solid geometry).
    Solid,
}

impl ModuleKind {
    pub const ALL: [ModuleKind; 4] = [
        ModuleKind::Megakernel,
        ModuleKind::Multipass,
        ModuleKind::Composite,
        ModuleKind::Solid,
    ];

    fn parts(self) -> &'static [(&'static str, &'static str)] {
        const STAGES: [(&str, &str); 14] = [
            ("common.wgsl", COMMON),
            ("instance.wgsl", INSTANCE),
            ("colour.wgsl", COLOUR),
            ("bezier.wgsl", BEZIER),
            ("subdiv.wgsl", SUBDIV),
            ("bezier_net.wgsl", BEZIER_NET),
            ("quadric.wgsl", QUADRIC),
            ("bound.wgsl", BOUND),
            ("shade.wgsl", SHADE),
            ("sample.wgsl", SAMPLE),
            ("queue.wgsl", QUEUE),
            ("split.wgsl", SPLIT),
            ("dice.wgsl", DICE),
            ("init.wgsl", INIT),
        ];
        const MEGA: [(&str, &str); 15] = concat_parts(STAGES, ("megakernel.wgsl", MEGAKERNEL));
        const MULTI: [(&str, &str); 15] = concat_parts(STAGES, ("multipass.wgsl", MULTIPASS));
        match self {
            ModuleKind::Megakernel => &MEGA,
            ModuleKind::Multipass => &MULTI,
            ModuleKind::Composite => &[
                ("common.wgsl", COMMON),
                ("instance.wgsl", INSTANCE),
                ("colour.wgsl", COLOUR),
                ("composite.wgsl", COMPOSITE),
            ],
            ModuleKind::Solid => &[
                ("common.wgsl", COMMON),
                ("instance.wgsl", INSTANCE),
                ("solid.wgsl", SOLID),
            ],
        }
    }
}

const fn concat_parts(
    stages: [(&'static str, &'static str); 14],
    last: (&'static str, &'static str),
) -> [(&'static str, &'static str); 15] {
    let mut out = [last; 15];
    let mut i = 0;
    while i < 14 {
        out[i] = stages[i];
        i += 1;
    }
    out
}

/// Adapter-dependent switches of the WGSL.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default)]
pub struct Variant {
    /// 64-bit atomic min/max for the z-test (`INT64`).
    pub int64: bool,
    /// `@coherent` on the queue payloads (`COHERENT`).
    pub coherent: bool,
    /// RSL shaders join the dice stage (`RSL`): the module gets the shading
    /// chunk of [`super::link::chunk`].
    pub rsl: bool,
    /// The adapter is a CPU one (lavapipe): the megakernel's smaller
    /// back-edge budget (`CPU_ADAPTER`).
    pub cpu_adapter: bool,
    /// The patch kinds the scene has (the rest is compiled out).
    pub kinds: SceneKinds,
}

/// Which patch kinds beyond plain Bezier patches a scene holds, and
/// whether it binds primitive variables to shader parameters. Each is a
/// WGSL constant (`SCENE_QUADRICS`, `SCENE_RATIONAL`, `SCENE_TABLES`,
/// `SCENE_PRIMVARS`) that `is_quadric`, `is_rational`, `is_table`
/// (common.wgsl) and `rsl_primvar_setup` (rsl_glue.wgsl) test first, so a
/// kind the scene lacks leaves constant-false branches that the driver's
/// compiler removes: its code is not in the scene's pipelines.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct SceneKinds {
    /// Quadric records (`PATCH_QUADRIC`: quadrics, points).
    pub quadrics: bool,
    /// Rational Bezier patches (`PATCH_FLAG_RATIONAL`: rational NuPatch).
    pub rational: bool,
    /// Subdivision table patches.
    pub tables: bool,
    /// Primitive variables bound to shader parameters (`primvars` != 0):
    /// without them every parameter read is a plain load.
    pub primvars: bool,
    /// Surfaces of solids (`Material.solid` != 0): without them the
    /// sampler has no fragment lists.
    pub solids: bool,
    /// Trimmed surfaces (`Material.trim` != 0): without them no trim test.
    pub trims: bool,
    /// Object instances (virtual patch indices, instance.wgsl): without
    /// them every patch read is its own record's.
    pub instances: bool,
    /// Atmosphere shaders (`Material.atmosphere_instance`): without them a
    /// dice batch does not look for one (no workgroup round after the
    /// surface).
    pub atmospheres: bool,
}

impl SceneKinds {
    /// Every kind: what a renderer assumes before it knows the scene.
    pub const ALL: SceneKinds = SceneKinds {
        quadrics: true,
        rational: true,
        tables: true,
        primvars: true,
        solids: true,
        trims: true,
        instances: true,
        atmospheres: true,
    };
    /// Plain Bezier patches only.
    pub const NONE: SceneKinds = SceneKinds {
        quadrics: false,
        rational: false,
        tables: false,
        primvars: false,
        solids: false,
        trims: false,
        instances: false,
        atmospheres: false,
    };

    /// The kinds of the records `patches` with the attribute entries
    /// `materials`.
    pub fn of(
        patches: &[crate::layout::GpuPatch],
        materials: &[crate::layout::GpuMaterial],
        instance_groups: usize,
    ) -> SceneKinds {
        use crate::layout::{
            PATCH_FLAG_RATIONAL, PATCH_QUADRIC, PATCH_TABLE_BEZIER, PATCH_TABLE_BORDER,
            PATCH_TABLE_REGULAR,
        };
        let mut k = SceneKinds::NONE;
        for p in patches {
            k.quadrics |= p.kind == PATCH_QUADRIC;
            k.rational |= p.flags & PATCH_FLAG_RATIONAL != 0;
            k.tables |= (PATCH_TABLE_REGULAR..=PATCH_TABLE_BORDER).contains(&p.kind)
                || p.kind == PATCH_TABLE_BEZIER;
            k.primvars |= p.primvars != 0;
        }
        k.solids = materials.iter().any(|m| m.solid != 0);
        k.trims = materials.iter().any(|m| m.trim != 0);
        k.instances = instance_groups > 0;
        k.atmospheres = materials
            .iter()
            .any(|m| m.atmosphere_instance != crate::layout::INSTANCE_NONE);
        k
    }

    /// The WGSL constants.
    fn prelude(self) -> String {
        format!(
            "// ---- scene kinds (gpu/shaders.rs)\nconst SCENE_QUADRICS: bool = {};\nconst SCENE_RATIONAL: bool = {};\nconst SCENE_TABLES: bool = {};\nconst SCENE_PRIMVARS: bool = {};\nconst SCENE_SOLIDS: bool = {};\nconst SCENE_TRIMS: bool = {};\nconst SCENE_INSTANCES: bool = {};\nconst SCENE_ATMOSPHERES: bool = {};\n",
            self.quadrics, self.rational, self.tables, self.primvars, self.solids, self.trims, self.instances, self.atmospheres
        )
    }
}

impl Default for SceneKinds {
    fn default() -> Self {
        SceneKinds::ALL
    }
}

impl Variant {
    fn defines(self) -> BTreeSet<&'static str> {
        let mut d = BTreeSet::new();
        if self.int64 {
            d.insert("INT64");
        }
        if self.coherent {
            d.insert("COHERENT");
        }
        if self.rsl {
            d.insert("RSL");
        }
        if self.cpu_adapter {
            d.insert("CPU_ADAPTER");
        }
        d
    }
}

/// The WGSL source of one module in one variant; `rsl` is the shading
/// chunk (runtime library, glue, generated dispatch), appended to the stage
/// modules when `variant.rsl` is set.
pub fn source(kind: ModuleKind, variant: Variant, rsl: &str) -> String {
    let defines = variant.defines();
    let mut out = variant.kinds.prelude();
    for (name, text) in kind.parts() {
        out.push_str(&format!("// ---- {name}\n"));
        out.push_str(&preprocess(text, &defines));
        out.push('\n');
    }
    if variant.rsl && matches!(kind, ModuleKind::Megakernel | ModuleKind::Multipass) {
        // the glue's own conditions (its loop budget on CPU adapters);
        // generated code has no directives
        out.push_str(&preprocess(rsl, &defines));
    }
    out
}

/// Keeps the lines whose enclosing `#ifdef`/`#ifndef` conditions hold.
/// Directive lines become blank lines, so line numbers inside a part stay
/// those of its file.
fn preprocess(text: &str, defines: &BTreeSet<&str>) -> String {
    // Each entry: (this branch is live, the enclosing context was live).
    let mut stack: Vec<(bool, bool)> = Vec::new();
    let mut out = String::with_capacity(text.len());
    for line in text.lines() {
        let trimmed = line.trim_start();
        let live = stack.last().is_none_or(|s| s.0);
        if let Some(name) = trimmed.strip_prefix("#ifdef ") {
            stack.push((live && defines.contains(name.trim()), live));
        } else if let Some(name) = trimmed.strip_prefix("#ifndef ") {
            stack.push((live && !defines.contains(name.trim()), live));
        } else if trimmed.starts_with("#else") {
            let (branch, outer) = stack.pop().expect("#else without #ifdef in pipeline WGSL");
            stack.push((outer && !branch, outer));
        } else if trimmed.starts_with("#endif") {
            stack.pop().expect("#endif without #ifdef in pipeline WGSL");
        } else if live {
            out.push_str(line);
        }
        out.push('\n');
    }
    assert!(stack.is_empty(), "unterminated #ifdef in pipeline WGSL");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn preprocessor_selects_branches() {
        let d: BTreeSet<&str> = ["A"].into_iter().collect();
        let text = "x\n#ifdef A\na\n#ifdef B\nab\n#else\nanb\n#endif\n#else\nna\n#endif\ny\n";
        let out = preprocess(text, &d);
        let kept: Vec<&str> = out.lines().filter(|l| !l.is_empty()).collect();
        assert_eq!(kept, ["x", "a", "anb", "y"]);
        assert_eq!(out.lines().count(), text.lines().count());
    }

    #[test]
    fn scene_kinds_come_from_the_records_and_reach_the_wgsl() {
        use crate::layout::*;
        let patch = |kind: u32, flags: u32| GpuPatch {
            kind,
            flags,
            ..bytemuck::Zeroable::zeroed()
        };
        let kinds = |p: &[GpuPatch]| SceneKinds::of(p, &[], 0);
        assert_eq!(kinds(&[patch(PATCH_BEZIER, 0)]), SceneKinds::NONE);
        assert_eq!(
            kinds(&[
                patch(PATCH_BEZIER, PATCH_FLAG_NORMALS),
                patch(PATCH_QUADRIC, 0)
            ]),
            SceneKinds {
                quadrics: true,
                ..SceneKinds::NONE
            }
        );
        assert_eq!(
            kinds(&[
                patch(PATCH_BEZIER, PATCH_FLAG_RATIONAL),
                patch(PATCH_TABLE_BORDER, 0)
            ]),
            SceneKinds {
                rational: true,
                tables: true,
                ..SceneKinds::NONE
            }
        );
        let bound = GpuPatch {
            primvars: 7,
            ..patch(PATCH_BEZIER, 0)
        };
        assert_eq!(
            kinds(&[bound]),
            SceneKinds {
                primvars: true,
                ..SceneKinds::NONE
            }
        );
        let solid = GpuMaterial {
            solid: crate::solid::material_word(Some(crate::SolidLeaf {
                solid: 0,
                leaf: 0,
                inward: false,
            })),
            atmosphere_instance: INSTANCE_NONE,
            ..bytemuck::Zeroable::zeroed()
        };
        assert_eq!(
            SceneKinds::of(&[patch(PATCH_BEZIER, 0)], &[solid], 0),
            SceneKinds {
                solids: true,
                ..SceneKinds::NONE
            }
        );
        let foggy = GpuMaterial {
            atmosphere_instance: 0,
            ..solid
        };
        assert_eq!(
            SceneKinds::of(&[patch(PATCH_BEZIER, 0)], &[foggy], 0),
            SceneKinds {
                solids: true,
                atmospheres: true,
                ..SceneKinds::NONE
            }
        );
        assert_eq!(
            SceneKinds::of(&[patch(PATCH_BEZIER, 0)], &[], 1),
            SceneKinds {
                instances: true,
                ..SceneKinds::NONE
            }
        );
        let variant = |kinds| Variant {
            kinds,
            ..Variant::default()
        };
        let none = source(ModuleKind::Megakernel, variant(SceneKinds::NONE), "");
        for name in [
            "SCENE_QUADRICS",
            "SCENE_RATIONAL",
            "SCENE_TABLES",
            "SCENE_PRIMVARS",
            "SCENE_SOLIDS",
            "SCENE_TRIMS",
            "SCENE_INSTANCES",
            "SCENE_ATMOSPHERES",
        ] {
            assert!(
                none.contains(&format!("const {name}: bool = false;")),
                "{name}"
            );
        }
        let all = source(ModuleKind::Megakernel, variant(SceneKinds::ALL), "");
        assert!(all.contains("const SCENE_QUADRICS: bool = true;"));
    }
}
