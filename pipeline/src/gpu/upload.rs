//! Scene → GPU data: patches, materials, lights and the frame uniforms, as
//! plain arrays (pure functions, tested without a device).

use super::layout::*;
use crate::scene::{Camera, FilterKind, Light, Projection, Scene, Surface};
use crate::settings::{BoundFormula, RenderSettings};
use crate::RenderError;

/// Lights one primitive may see (bounds the shade loop for the slice budget).
pub const MAX_LIGHTS_PER_PRIMITIVE: usize = 256;

/// Filter support in samples per axis above which compositing is refused
/// (bounds the composite loop).
const MAX_FILTER_SAMPLES: f32 = 200.0;

pub struct SceneData {
    /// Of the patches (All / Init All), how many are regular subdivision
    /// faces as Bezier patches and how many table patches.
    pub subdivision_patches: [u64; 2],
    /// The scene's patch records: its Bezier patches, the regular
    /// subdivision faces as Bezier patches, every subdivision face as a
    /// table patch, the quadrics.
    pub patches: Vec<GpuPatch>,
    /// Subdivision tables and the base faces' ring points.
    pub subdiv_tables: Vec<u32>,
    pub subdiv_points: Vec<[f32; 4]>,
    /// Per subdivision base face (`Patch.source`): (mesh, level-1 face).
    pub subdiv_faces: Vec<[u32; 2]>,
    pub subdiv_configs: usize,
    pub materials: Vec<GpuMaterial>,
    pub lights: Vec<GpuLight>,
    pub light_indices: Vec<u32>,
    /// The split queue's initial content, each patch over its whole range:
    /// with regular subdivision faces as Bezier patches (All, Init All),
    /// and with every subdivision face a table patch (Only Border).
    pub initial_items: Vec<WorkItem>,
    pub initial_items_border: Vec<WorkItem>,
    pub shading: super::upload_shading::ShadingData,
    /// Texture table and texels (`texture.wgsl`'s bindings).
    pub textures: crate::texture::TextureBuffers,
    /// The solids' trees (`crate::solid::solid_words`).
    pub solid_nodes: Vec<u32>,
    /// The trim sets, banded (`gpu::trim_pack`, `sample.wgsl`'s `trim_data`).
    pub trim_words: Vec<[u32; 4]>,
    /// Object instances (`gpu::instance_pack`, `instance.wgsl`); their
    /// virtual patch indices are in `initial_items`.
    pub instances: super::instance_pack::InstanceData,
}

impl SceneData {
    /// Whether the records render in batches where they do not fit one
    /// binding (`gpu::batches`): not with object instances (a virtual
    /// index reaches any prototype record) or solids (their fragment
    /// lists live across the frame).
    pub fn batchable(&self) -> bool {
        self.instances.groups.is_empty()
            && !self.materials.iter().any(|m| m.solid != 0)
            && super::batches::ascending(&self.initial_items)
            && super::batches::ascending(&self.initial_items_border)
    }

    /// Whether every buffer fits a binding of `max` bytes (the records,
    /// ring points and work items of a batchable scene come in batches);
    /// the error names
    /// the first that does not.
    pub fn check_sizes(&self, max: u64) -> Result<(), RenderError> {
        let bytes = |n: usize, each: usize| n as u64 * each as u64;
        let batched = |n: u64| if self.batchable() { 0 } else { n };
        let sizes = [
            (
                "patch records",
                batched(bytes(self.patches.len(), std::mem::size_of::<GpuPatch>())),
            ),
            (
                "materials (attribute sets)",
                bytes(self.materials.len(), std::mem::size_of::<GpuMaterial>()),
            ),
            (
                "lights",
                bytes(self.lights.len(), std::mem::size_of::<GpuLight>()),
            ),
            ("light lists", bytes(self.light_indices.len(), 4)),
            (
                "initial work items",
                batched(bytes(
                    self.initial_items.len(),
                    std::mem::size_of::<WorkItem>(),
                )),
            ),
            (
                "initial work items (only border)",
                batched(bytes(
                    self.initial_items_border.len(),
                    std::mem::size_of::<WorkItem>(),
                )),
            ),
            (
                "subdivision points",
                batched(bytes(self.subdiv_points.len(), 16)),
            ),
            ("subdivision tables", bytes(self.subdiv_tables.len(), 4)),
            ("shader parameters", bytes(self.shading.params.len(), 4)),
            (
                "shader instances",
                bytes(
                    self.shading.instances.len(),
                    std::mem::size_of::<GpuShaderInstance>(),
                ),
            ),
            ("space matrices", bytes(self.shading.matrices.len(), 64)),
            ("texture table", bytes(self.textures.table.len(), 4)),
            (
                "texture texels",
                bytes(
                    self.textures
                        .paged
                        .as_ref()
                        .map_or(self.textures.texels.len(), |p| p.texel_words() as usize),
                    4,
                ),
            ),
            ("solid trees", bytes(self.solid_nodes.len(), 4)),
            ("trim curves", bytes(self.trim_words.len(), 16)),
            (
                "object instances",
                bytes(
                    self.instances.instances.len(),
                    std::mem::size_of::<super::layout::GpuObjectInstance>(),
                ),
            ),
        ];
        for (what, n) in sizes {
            if n > max {
                return Err(RenderError::Scene(format!(
                    "the scene's {what} need {n} bytes; this device binds at most {max} bytes per buffer \
                     (the scene is too large for one frame on this device: split it into fewer primitives)"
                )));
            }
        }
        Ok(())
    }
}

/// `GpuMaterial::trim` and `trim_flags` of a primitive trimmed by `trim`.
fn trim_words(trim: Option<(u32, bool)>, headers: &[u32]) -> (u32, u32) {
    match trim.and_then(|(set, keep_inside)| headers.get(set as usize).map(|h| (h, keep_inside))) {
        Some((&h, keep_inside)) => (h + 1, if keep_inside { 0 } else { TRIM_KEEP_OUTSIDE }),
        None => (0, 0),
    }
}

fn finite(values: &[f32]) -> bool {
    values.iter().all(|v| v.is_finite())
}

pub fn scene_data(scene: &Scene) -> Result<SceneData, RenderError> {
    scene_data_cached(scene, &mut None)
}

/// [`scene_data`] with the subdivision tables kept in `cache` (rebuilt only
/// when the meshes' topology or tags change).
pub fn scene_data_cached(
    scene: &Scene,
    cache: &mut Option<crate::subdiv_gpu::SubdivTopology>,
) -> Result<SceneData, RenderError> {
    let bad = |m: String| Err(RenderError::Scene(m));
    let meshes = &scene.subdivision_meshes;
    let mut subdiv = crate::subdiv_gpu::cached_topology(meshes, cache)
        .and_then(|t| {
            // a bad attributes index is reported below
            let color = |a: u32| {
                scene
                    .attributes
                    .get(a as usize)
                    .map_or([1.0; 3], |a| a.color)
            };
            crate::subdiv_gpu::subdiv_data_with(meshes, t, color, &mesh_primvars(scene))
        })
        .map_err(RenderError::Scene)?;
    if !subdiv.points.iter().all(|p| finite(p)) {
        return bad("a subdivision mesh has a NaN or infinite point".into());
    }
    // the primitives' own colours (the attributes' are checked with them)
    let mesh_colors = meshes.iter().filter_map(|m| m.color.as_ref());
    if !mesh_colors.flat_map(|c| &c.values).all(|c| finite(c)) {
        return bad("a subdivision mesh has a NaN or infinite colour".into());
    }
    let all_patches = &scene.patches;
    let mut patches = Vec::with_capacity(all_patches.len());
    for (i, p) in all_patches.iter().enumerate() {
        if p.attributes as usize >= scene.attributes.len() {
            return bad(format!(
                "patch {i} names attributes {} of {}",
                p.attributes,
                scene.attributes.len()
            ));
        }
        if !finite(p.points.as_flattened()) || !finite(&p.uv) {
            return bad(format!("patch {i} has a NaN or infinite coordinate"));
        }
        let mut cp = [[0.0; 4]; 16];
        for (d, s) in cp.iter_mut().zip(&p.points) {
            *d = [s[0], s[1], s[2], 1.0];
        }
        // RISpec: s and t default to the primitive's u and v
        let [u0, u1, v0, v1] = p.uv;
        let st = p.st.unwrap_or([[u0, v0], [u1, v0], [u0, v1], [u1, v1]]);
        if !finite(st.as_flattened()) {
            return bad(format!(
                "patch {i} has a NaN or infinite texture coordinate"
            ));
        }
        if p.cs.is_some_and(|cs| !finite(cs.as_flattened())) {
            return bad(format!("patch {i} has a NaN or infinite colour"));
        }
        let cs =
            p.cs.unwrap_or([scene.attributes[p.attributes as usize].color; 4]);
        if p.n.is_some_and(|n| !finite(n.as_flattened())) {
            return bad(format!("patch {i} has a NaN or infinite normal"));
        }
        if let Some(n) = p.n {
            // corner k's normal in the w of control points 3k .. 3k + 2
            for (d, x) in cp.iter_mut().zip(n.as_flattened()) {
                d[3] = *x;
            }
        }
        let mut flags = if p.n.is_some() { PATCH_FLAG_NORMALS } else { 0 };
        if let Some(w) = p.weights {
            if p.n.is_some() {
                return bad(format!("patch {i} has both weights and normals"));
            }
            if !w.iter().all(|w| w.is_finite() && *w > 0.0) {
                return bad(format!(
                    "patch {i} has a weight that is not positive and finite"
                ));
            }
            for (d, w) in cp.iter_mut().zip(w) {
                d[3] = w;
            }
            flags |= PATCH_FLAG_RATIONAL;
        }
        patches.push(GpuPatch {
            cp,
            uv: p.uv,
            st: [
                [st[0][0], st[0][1], st[1][0], st[1][1]],
                [st[2][0], st[2][1], st[3][0], st[3][1]],
            ],
            cs: cs.map(|[r, g, b]| [r, g, b, 1.0]),
            attributes: p.attributes,
            kind: PATCH_BEZIER,
            source: NO_SOURCE,
            rotation: 0,
            ring: u32::MAX,
            config: u32::MAX,
            flags,
            primvars: 0,
        });
    }
    for a in subdiv
        .bezier
        .iter()
        .chain(&subdiv.table_patches)
        .map(|p| p.attributes)
    {
        if a as usize >= scene.attributes.len() {
            return bad(format!(
                "a subdivision mesh names attributes {a} of {}",
                scene.attributes.len()
            ));
        }
    }
    let bezier_start = patches.len() as u32;
    patches.extend_from_slice(&subdiv.bezier);
    let table_start = patches.len() as u32;
    patches.extend_from_slice(&subdiv.table_patches);
    let net_start = patches.len() as u32;
    net_records(scene, &mut subdiv, &mut patches)?;
    let quadric_start = patches.len() as u32;
    for (i, q) in scene.quadrics.iter().enumerate() {
        patches.push(quadric_record(i, q, scene)?);
    }
    let layout = super::instance_pack::RecordLayout {
        quadric_start,
        net_start,
        mesh_bezier: mesh_ranges(&subdiv.bezier, &subdiv.faces, meshes.len(), bezier_start)?,
        mesh_table: mesh_ranges(
            &subdiv.table_patches,
            &subdiv.faces,
            meshes.len(),
            table_start,
        )?,
        table_start,
        regular: subdiv.regular.clone(),
    };
    let instances =
        super::instance_pack::pack_instances(scene, &layout).map_err(RenderError::Scene)?;
    let mut shading = super::upload_shading::shading_data(scene)?;
    let starts = RecordStarts {
        bezier: bezier_start,
        table: table_start,
        net: net_start,
        quadric: quadric_start,
    };
    primvar_records(scene, &subdiv, &starts, &mut patches, &mut shading)?;
    let instance = |what: &str, i: usize, inst: Option<u32>| match inst {
        Some(k) if k as usize >= scene.shaders.instances.len() => Err(RenderError::Scene(format!(
            "{what} {i} names shader instance {k} of {}",
            scene.shaders.instances.len()
        ))),
        Some(k) => Ok(k),
        None => Ok(INSTANCE_NONE),
    };
    let (trim_words_packed, trim_headers) =
        super::trim_pack::pack_trims(&scene.trim_sets).map_err(RenderError::Scene)?;
    let mut materials = Vec::with_capacity(scene.attributes.len());
    let mut light_indices = Vec::new();
    for (i, a) in scene.attributes.iter().enumerate() {
        if a.lights.len() > MAX_LIGHTS_PER_PRIMITIVE {
            return bad(format!(
                "attributes {i} switch on {} lights; at most {MAX_LIGHTS_PER_PRIMITIVE} per primitive are supported",
                a.lights.len()
            ));
        }
        if let Some(l) = a.lights.iter().find(|&&l| l as usize >= scene.lights.len()) {
            return bad(format!(
                "attributes {i} name light {l} of {}",
                scene.lights.len()
            ));
        }
        let (surface, specular, coefficients) = match a.surface {
            Surface::Plastic {
                ka,
                kd,
                ks,
                roughness,
                specular_color: c,
            } => (
                SURFACE_PLASTIC,
                [c[0], c[1], c[2], roughness],
                [ka, kd, ks, 0.0],
            ),
            Surface::Matte { ka, kd } => (SURFACE_MATTE, [0.0; 4], [ka, kd, 0.0, 0.0]),
            Surface::Constant => (SURFACE_CONSTANT, [0.0; 4], [0.0; 4]),
            Surface::DefaultSurface => (SURFACE_DEFAULT, [0.0; 4], [0.0; 4]),
        };
        if !finite(&specular) || !finite(&coefficients) || !finite(&a.color) || !finite(&a.opacity)
        {
            return bad(format!("attributes {i} have a NaN or infinite value"));
        }
        if !(a.shading_rate.is_finite() && a.shading_rate > 0.0) {
            return bad(format!(
                "attributes {i}: ShadingRate must be positive, not {}",
                a.shading_rate
            ));
        }
        materials.push(GpuMaterial {
            color: [a.color[0], a.color[1], a.color[2], a.shading_rate],
            opacity: [a.opacity[0], a.opacity[1], a.opacity[2], 1.0],
            specular,
            coefficients,
            surface,
            light_start: light_indices.len() as u32,
            light_count: a.lights.len() as u32,
            flags: if a.constant_shading {
                MATERIAL_CONSTANT_SHADING
            } else {
                0
            } | if a.matte { MATERIAL_MATTE } else { 0 },
            surface_instance: instance("attributes", i, a.surface_shader)?,
            displacement_instance: instance("attributes", i, a.displacement)?,
            object_space: shading.object_spaces[i],
            displacement_bound: a.displacement_bound,
            solid: crate::solid::material_word(a.solid),
            trim: trim_words(a.trim, &trim_headers).0,
            trim_flags: trim_words(a.trim, &trim_headers).1,
            atmosphere_instance: instance("attributes", i, a.atmosphere)?,
            lookups: shading.attribute_lookups[i],
            pad: [0; 3],
        });
        if let Some((set, _)) = a.trim {
            if set as usize >= scene.trim_sets.len() {
                return bad(format!(
                    "attributes {i} name trim set {set} of {}",
                    scene.trim_sets.len()
                ));
            }
        }
        if let Some(l) = a.solid {
            let uses_leaf = scene
                .solids
                .get(l.solid as usize)
                .is_some_and(|s| s.nodes.contains(&crate::solid::SolidNode::Leaf(l.leaf)));
            if !uses_leaf || l.solid >= 1 << 24 {
                return bad(format!(
                    "attributes {i}: solid {} has no leaf {}",
                    l.solid, l.leaf
                ));
            }
        }
        if !(a.displacement_bound.is_finite() && a.displacement_bound >= 0.0) {
            return bad(format!(
                "attributes {i}: displacement bound {} must be finite and not negative",
                a.displacement_bound
            ));
        }
        light_indices.extend_from_slice(&a.lights);
    }
    for (i, l) in scene.lights.iter().enumerate() {
        let values: Vec<f32> = match *l {
            Light::Ambient { intensity, color } => [&[intensity][..], &color].concat(),
            Light::Distant {
                intensity,
                color,
                from,
                to,
            } => [&[intensity][..], &color, &from, &to].concat(),
            Light::Point {
                intensity,
                color,
                from,
            } => [&[intensity][..], &color, &from].concat(),
        };
        if !finite(&values) {
            return bad(format!("light {i} has a NaN or infinite parameter"));
        }
    }
    let mut lights: Vec<GpuLight> = scene.lights.iter().map(gpu_light).collect();
    for (i, l) in lights.iter_mut().enumerate() {
        l.instance = instance("light", i, scene.light_shaders.get(i).copied().flatten())?;
    }
    let item = WorkItem::whole;
    let scene_items = (0..all_patches.len() as u32).map(item);
    let irregular = (0..subdiv.regular.len() as u32)
        .filter(|&i| !subdiv.regular[i as usize])
        .map(|i| item(table_start + i));
    let quadric_items = (quadric_start..patches.len() as u32).map(item);
    let initial_items: Vec<WorkItem> = scene_items
        .clone()
        .chain((bezier_start..table_start).map(item))
        .chain(irregular)
        .chain((net_start..quadric_start).map(item))
        .chain(quadric_items.clone())
        .chain(instances.items.iter().copied().map(item))
        .collect();
    let initial_items_border = scene_items
        .chain((table_start..quadric_start).map(item))
        .chain(quadric_items)
        .chain(instances.items_border.iter().copied().map(item))
        .collect();
    let subdivision_patches = [
        subdiv.bezier.len() as u64,
        (subdiv.table_patches.len() - subdiv.bezier.len()) as u64,
    ];
    // Storage bindings may not be empty.
    if materials.is_empty() {
        materials.push(GpuMaterial::zeroed());
    }
    if light_indices.is_empty() {
        light_indices.push(0);
    }
    let mut data = SceneData {
        subdivision_patches,
        patches,
        subdiv_configs: subdiv.configs,
        subdiv_tables: if subdiv.tables.is_empty() {
            vec![0]
        } else {
            subdiv.tables
        },
        subdiv_points: if subdiv.points.is_empty() {
            vec![[0.0; 4]]
        } else {
            subdiv.points
        },
        subdiv_faces: subdiv.faces,
        initial_items_border,
        materials,
        lights,
        light_indices,
        initial_items,
        shading,
        // packed by `Renderer::prepare`, which knows the device's binding
        textures: Default::default(),
        solid_nodes: crate::solid::solid_words(&scene.solids).map_err(RenderError::Scene)?,
        trim_words: trim_words_packed,
        instances,
    };
    if data.lights.is_empty() {
        data.lights.push(GpuLight::zeroed());
    }
    if data.patches.is_empty() {
        data.patches.push(GpuPatch::zeroed());
    }
    Ok(data)
}

use bytemuck::Zeroable;

/// Each mesh's run `[first, end)` of `records` (subdivision records, in
/// mesh order, numbered from `start`), by their base faces' meshes.
fn mesh_ranges(
    records: &[GpuPatch],
    faces: &[[u32; 2]],
    meshes: usize,
    start: u32,
) -> Result<Vec<[u32; 2]>, RenderError> {
    let mut ranges = vec![[u32::MAX, 0]; meshes];
    for (i, r) in records.iter().enumerate() {
        let Some(&[mesh, _]) = faces.get(r.source as usize) else {
            return Err(RenderError::Scene(format!(
                "subdivision record {i} has no base face"
            )));
        };
        let at = start + i as u32;
        let range = &mut ranges[mesh as usize];
        if range[0] == u32::MAX {
            *range = [at, at + 1];
        } else if range[1] == at {
            range[1] = at + 1;
        } else {
            return Err(RenderError::Scene(format!(
                "subdivision mesh {mesh}'s records are not contiguous"
            )));
        }
    }
    Ok(ranges
        .into_iter()
        .map(|r| if r[0] == u32::MAX { [start, start] } else { r })
        .collect())
}

/// The Bezier nets as table patches: their configurations appended to the
/// subdivision tables, their rings (homogeneous) to the ring points, one
/// record each with a `source` past the subdivision faces (so that the
/// pieces of a net share its stochastic seed).
fn net_records(
    scene: &Scene,
    subdiv: &mut crate::subdiv_gpu::SubdivData,
    patches: &mut Vec<GpuPatch>,
) -> Result<(), RenderError> {
    if scene.bezier_nets.is_empty() {
        return Ok(());
    }
    let degrees: Vec<[u32; 2]> = scene.bezier_nets.iter().map(|n| n.degree).collect();
    for (i, net) in scene.bezier_nets.iter().enumerate() {
        net.check()
            .map_err(|e| RenderError::Scene(format!("Bezier net {i}: {e}")))?;
        if net.attributes as usize >= scene.attributes.len() {
            return Err(RenderError::Scene(format!(
                "Bezier net {i} names attributes {} of {}",
                net.attributes,
                scene.attributes.len()
            )));
        }
        let corners = net.st.iter().flatten().flatten();
        if !finite(&net.uv)
            || !corners
                .chain(net.cs.iter().flatten().flatten())
                .all(|x| x.is_finite())
        {
            return Err(RenderError::Scene(format!(
                "Bezier net {i} has a NaN or infinite parameter, st or colour"
            )));
        }
    }
    let (words, offsets) = crate::bezier_net::net_tables(&degrees, subdiv.tables.len() as u32);
    subdiv.tables.extend(words);
    for (i, net) in scene.bezier_nets.iter().enumerate() {
        let [u0, u1, v0, v1] = net.uv;
        let st = net.st.unwrap_or([[u0, v0], [u1, v0], [u0, v1], [u1, v1]]);
        let cs = net
            .cs
            .unwrap_or([scene.attributes[net.attributes as usize].color; 4]);
        let mut patch = GpuPatch::zeroed();
        patch.uv = net.uv;
        patch.st = [
            [st[0][0], st[0][1], st[1][0], st[1][1]],
            [st[2][0], st[2][1], st[3][0], st[3][1]],
        ];
        patch.cs = cs.map(|[r, g, b]| [r, g, b, 1.0]);
        patch.attributes = net.attributes;
        patch.kind = PATCH_TABLE_BEZIER;
        patch.source = (subdiv.faces.len() + i) as u32;
        patch.config = offsets[&net.degree];
        patch.ring = subdiv.points.len() as u32;
        subdiv.points.extend(crate::bezier_net::ring_points(net));
        patches.push(patch);
    }
    Ok(())
}

/// A binding's size word for a table patch's channel (rsl_glue.wgsl's
/// `PRIMVAR_CHANNEL`; the low bits: the channel).
const PRIMVAR_CHANNEL: u32 = 0x8000_0000;

/// The first of the shading globals' binding words (`Cs`, `Os`, `s`, `t`:
/// rsl_glue.wgsl's `PRIMVAR_GLOBAL_WORD`), past any parameter's.
const PRIMVAR_GLOBAL_WORD: u32 = 0xffff_ff00;

/// Where each kind's records start in the patch records.
struct RecordStarts {
    bezier: u32,
    table: u32,
    net: u32,
    quadric: u32,
}

/// The scene's bindings on subdivision meshes, in binding order (the
/// `bound` list of [`crate::subdiv_gpu::subdiv_data_with`]).
fn mesh_primvars(scene: &Scene) -> Vec<crate::subdiv_gpu::MeshPrimvar<'_>> {
    scene
        .primvars
        .iter()
        .filter_map(|b| match b.primitive {
            crate::shading::PrimitiveRef::Mesh { mesh, class } => {
                Some(crate::subdiv_gpu::MeshPrimvar {
                    mesh,
                    class,
                    values: &b.values,
                })
            }
            _ => None,
        })
        .collect()
}

/// A table-root record's header in its binding block (`rsl_glue.wgsl`'s
/// `rsl_primvar_setup`): its (u0, u1, v0, v1), where its split children
/// find their place; a net's degrees (u | v << 8, rational << 16) and, if
/// rational, its control weights; 0 for a subdivision face.
fn table_header(uv: [f32; 4], net: Option<&crate::BezierNet>) -> Vec<u32> {
    let mut h: Vec<u32> = uv.iter().map(|x| x.to_bits()).collect();
    match net {
        None => h.push(0),
        Some(n) => {
            let rational = n.points.iter().any(|p| p[3] != 1.0);
            h.push(n.degree[0] | n.degree[1] << 8 | u32::from(rational) << 16);
            if rational {
                h.extend(n.points.iter().map(|p| p[3].to_bits()));
            }
        }
    }
    h
}

/// Writes the primitive variables bound to shader parameters into the
/// parameter words, per patch record (rsl_glue.wgsl's `rsl_primvar`):
/// `count | header words << 16`, the header (table roots:
/// [`table_header`]), then per binding the parameter's absolute first
/// word, its components, values per component (4, 16, or a net's control
/// count), the values. A subdivision mesh's bindings become every face's
/// corner values, on its table patch and its Bezier twin.
fn primvar_records(
    scene: &Scene,
    subdiv: &crate::subdiv_gpu::SubdivData,
    starts: &RecordStarts,
    patches: &mut [GpuPatch],
    shading: &mut super::upload_shading::ShadingData,
) -> Result<(), RenderError> {
    use crate::shading::PrimitiveRef;
    let bad = |m: String| Err(RenderError::Scene(m));
    // per record: its header and its bindings (absolute word, values)
    type Bound = (Vec<u32>, Vec<(u32, u32, Vec<Vec<f32>>)>);
    let mut by_record: std::collections::BTreeMap<u32, Bound> = Default::default();
    let mut mesh_binding = 0;
    // the Bezier twin of each table patch that has one
    let twins: Vec<Option<u32>> = subdiv
        .regular
        .iter()
        .scan(0u32, |next, &r| {
            let twin = r.then_some(*next);
            *next += u32::from(r);
            Some(twin)
        })
        .collect();
    for (i, b) in scene.primvars.iter().enumerate() {
        let comps = b.values.len();
        // a shader parameter's words, or a shading global's (its own words
        // past every parameter's, rsl_glue.wgsl PRIMVAR_GLOBAL_WORD)
        let (word, fits) = if b.instance == crate::shading::GLOBAL_BINDING {
            let wanted = if b.offset <= crate::shading::GLOBAL_OS {
                3
            } else {
                1
            };
            (
                PRIMVAR_GLOBAL_WORD + b.offset,
                b.offset <= crate::shading::GLOBAL_T && comps == wanted,
            )
        } else {
            let Some(inst) = scene.shaders.instances.get(b.instance as usize) else {
                return bad(format!(
                    "primitive variable binding {i} names no shader instance"
                ));
            };
            (
                shading.instances[b.instance as usize].params + b.offset,
                b.offset as usize + comps <= inst.params.len(),
            )
        };
        let size = b.values.first().map_or(0, Vec::len);
        let net_size = match b.primitive {
            PrimitiveRef::Net(n) => scene
                .bezier_nets
                .get(n as usize)
                .map(|n| ((n.degree[0] + 1) * (n.degree[1] + 1)) as usize),
            _ => None,
        };
        let sized = match b.primitive {
            PrimitiveRef::Mesh { .. } => true,
            PrimitiveRef::Net(_) => size == 4 || Some(size) == net_size,
            _ => size == 4 || size == 16,
        };
        if !(comps == 1 || comps == 3)
            || !sized
            || b.values.iter().any(|v| v.len() != size || !finite(v))
            || !fits
        {
            return bad(format!("primitive variable binding {i} is malformed"));
        }
        // a binding of `size` values per component (or a channel's size
        // word, with no values)
        let mut add_sized = |record: u32, header: Vec<u32>, size: u32, values: Vec<Vec<f32>>| {
            by_record
                .entry(record)
                .or_insert_with(|| (header, Vec::new()))
                .1
                .push((word, size, values));
        };
        let size_of = |values: &[Vec<f32>]| values[0].len() as u32;
        match b.primitive {
            PrimitiveRef::Patch(p) if (p as usize) < scene.patches.len() => {
                add_sized(p, Vec::new(), size as u32, b.values.clone());
            }
            PrimitiveRef::Quadric(q) if (q as usize) < scene.quadrics.len() => {
                add_sized(
                    starts.quadric + q,
                    Vec::new(),
                    size as u32,
                    b.values.clone(),
                );
            }
            PrimitiveRef::Net(n) if (n as usize) < scene.bezier_nets.len() => {
                let net = &scene.bezier_nets[n as usize];
                add_sized(
                    starts.net + n,
                    table_header(net.uv, Some(net)),
                    size as u32,
                    b.values.clone(),
                );
            }
            PrimitiveRef::Mesh { mesh, .. } if (mesh as usize) < scene.subdivision_meshes.len() => {
                let k = mesh_binding;
                mesh_binding += 1;
                use crate::subdiv_gpu::FaceValues;
                let mut channel_of = None;
                for (t, on_faces) in subdiv.face_primvars.iter().enumerate() {
                    let Some((_, on_face)) = on_faces.iter().find(|(j, _)| *j == k) else {
                        continue;
                    };
                    // the table patch's values and its Bezier twin's
                    let (table_values, twin_values): (Vec<Vec<f32>>, Option<Vec<Vec<f32>>>) =
                        match on_face {
                            FaceValues::Corners(c) => {
                                let v: Vec<Vec<f32>> = c.iter().map(|c| c.to_vec()).collect();
                                (v.clone(), Some(v))
                            }
                            FaceValues::Channel { channel, bezier } => {
                                channel_of = Some(*channel);
                                (
                                    vec![Vec::new(); comps],
                                    bezier
                                        .as_ref()
                                        .map(|b| b.iter().map(|c| c.to_vec()).collect()),
                                )
                            }
                        };
                    let all = table_values.iter().chain(twin_values.iter().flatten());
                    if !all.clone().all(|v| finite(v)) {
                        return bad(format!(
                            "primitive variable binding {i} refines to a NaN or infinite value"
                        ));
                    }
                    let table = starts.table + t as u32;
                    let header = table_header(patches[table as usize].uv, None);
                    match channel_of.take() {
                        Some(ch) => add_sized(table, header, PRIMVAR_CHANNEL | ch, table_values),
                        None => {
                            let size = size_of(&table_values);
                            add_sized(table, header, size, table_values)
                        }
                    }
                    if let (Some(twin), Some(v)) = (twins[t], twin_values) {
                        add_sized(starts.bezier + twin, Vec::new(), size_of(&v), v);
                    }
                }
            }
            _ => return bad(format!("primitive variable binding {i} names no primitive")),
        }
    }
    for (record, (header, bindings)) in by_record {
        if bindings.len() > 0xffff || header.len() > 0xffff {
            return bad(format!(
                "patch record {record} has {} primitive-variable bindings (at most 65535)",
                bindings.len()
            ));
        }
        patches[record as usize].primvars = shading.params.len() as u32 + 1;
        shading
            .params
            .push(bindings.len() as u32 | (header.len() as u32) << 16);
        shading.params.extend(header);
        for (word, size, values) in bindings {
            shading.params.push(word);
            shading.params.push(values.len() as u32);
            shading.params.push(size);
            for v in &values {
                shading.params.extend(v.iter().map(|x| x.to_bits()));
            }
        }
    }
    Ok(())
}

/// Quadric `i`'s patch record (see [`PATCH_QUADRIC`]).
fn quadric_record(i: usize, q: &crate::Quadric, scene: &Scene) -> Result<GpuPatch, RenderError> {
    let bad = |m: String| {
        Err(RenderError::Scene(format!(
            "quadric {i} ({}) {m}",
            q.shape.name()
        )))
    };
    let Some(a) = scene.attributes.get(q.attributes as usize) else {
        return bad(format!(
            "names attributes {} of {}",
            q.attributes,
            scene.attributes.len()
        ));
    };
    let g = q.shape.gpu();
    let numbers: Vec<f32> = g.a.iter().chain([&g.thetamax]).map(|&x| x as f32).collect();
    let m = q.object_to_camera;
    if !finite(&numbers) || !finite(m.as_flattened()) {
        return bad("has a NaN or infinite parameter".into());
    }
    if m[0][3] != 0.0 || m[1][3] != 0.0 || m[2][3] != 0.0 || m[3][3] != 1.0 {
        return bad("has a projective transform".into());
    }
    let mut cp = [[0.0; 4]; 16];
    // the matrix's rows (it is stored by columns)
    for (r, row) in cp.iter_mut().take(3).enumerate() {
        *row = [m[0][r], m[1][r], m[2][r], m[3][r]];
    }
    cp[3] = [numbers[0], numbers[1], numbers[2], numbers[3]];
    cp[4] = [numbers[4], numbers[5], numbers[6], numbers[7]];
    let st =
        q.st.unwrap_or([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [1.0, 1.0]]);
    if !finite(st.as_flattened()) {
        return bad("has a NaN or infinite texture coordinate".into());
    }
    if q.cs.is_some_and(|cs| !finite(cs.as_flattened())) {
        return bad("has a NaN or infinite colour".into());
    }
    let cs = q.cs.unwrap_or([a.color; 4]);
    Ok(GpuPatch {
        cp,
        uv: [0.0, 1.0, 0.0, 1.0],
        st: [
            [st[0][0], st[0][1], st[1][0], st[1][1]],
            [st[2][0], st[2][1], st[3][0], st[3][1]],
        ],
        cs: cs.map(|[r, g, b]| [r, g, b, 1.0]),
        attributes: q.attributes,
        kind: PATCH_QUADRIC,
        source: NO_SOURCE,
        rotation: 0,
        ring: u32::MAX,
        config: g.shape,
        flags: 0,
        primvars: 0,
    })
}

fn gpu_light(l: &Light) -> GpuLight {
    let scaled = |i: f32, c: [f32; 3]| [i * c[0], i * c[1], i * c[2], 0.0];
    match *l {
        Light::Ambient { intensity, color } => GpuLight {
            color: scaled(intensity, color),
            position: [0.0; 4],
            direction: [0.0; 4],
            kind: LIGHT_AMBIENT,
            instance: INSTANCE_NONE,
            pad: [0; 2],
        },
        Light::Distant {
            intensity,
            color,
            from,
            to,
        } => {
            let d = glam::Vec3::from(to) - glam::Vec3::from(from);
            let d = d.try_normalize().unwrap_or(glam::Vec3::Z);
            GpuLight {
                color: scaled(intensity, color),
                position: [0.0; 4],
                direction: [d.x, d.y, d.z, 0.0],
                kind: LIGHT_DISTANT,
                instance: INSTANCE_NONE,
                pad: [0; 2],
            }
        }
        Light::Point {
            intensity,
            color,
            from,
        } => GpuLight {
            color: scaled(intensity, color),
            position: [from[0], from[1], from[2], 1.0],
            direction: [0.0; 4],
            kind: LIGHT_POINT,
            instance: INSTANCE_NONE,
            pad: [0; 2],
        },
    }
}

/// Checks the camera and builds the uniforms (queue capacity, raster pass
/// and workgroup count are filled in by the executor).
pub fn frame_uniforms(
    camera: &Camera,
    settings: &RenderSettings,
    num_patches: u32,
) -> Result<FrameUniforms, RenderError> {
    let bad = |m: String| Err(RenderError::Scene(m));
    let [w, h] = camera.resolution;
    let [sx, sy] = camera.pixel_samples;
    if w == 0 || h == 0 || w > 16384 || h > 16384 {
        return bad(format!("image size {w}x{h} is out of range (1..16384)"));
    }
    if sx == 0 || sy == 0 || sx > 64 || sy > 64 {
        return bad(format!("PixelSamples {sx} {sy} out of range (1..64)"));
    }
    let [l, r, b, t] = camera.screen_window;
    if !finite(&camera.screen_window) || l == r || b == t {
        return bad(format!("degenerate ScreenWindow {l} {r} {b} {t}"));
    }
    let [near, far] = camera.clipping;
    if !(near > 0.0 && far > near) {
        return bad(format!("Clipping {near} {far}: need 0 < near < far"));
    }
    let fw = camera.filter.width;
    if !(fw[0] > 0.0
        && fw[1] > 0.0
        && fw[0] * sx as f32 <= MAX_FILTER_SAMPLES
        && fw[1] * sy as f32 <= MAX_FILTER_SAMPLES)
    {
        return bad(format!(
            "PixelFilter width {} {} is out of range for {sx}x{sy} samples",
            fw[0], fw[1]
        ));
    }
    let (perspective, projection_scale) = match camera.projection {
        Projection::Perspective { fov_degrees } => {
            if !(fov_degrees > 0.0 && fov_degrees < 180.0) {
                return bad(format!(
                    "perspective fov {fov_degrees} must be in (0, 180) degrees"
                ));
            }
            (1, 1.0 / (fov_degrees.to_radians() * 0.5).tan())
        }
        Projection::Orthographic => (0, 1.0),
    };
    let (wf, hf) = (w as f32, h as f32);
    let filter_kind = match camera.filter.kind {
        FilterKind::Box => 0,
        FilterKind::Gaussian => 1,
        FilterKind::Triangle => 2,
        FilterKind::CatmullRom => 3,
        FilterKind::Sinc => 4,
    };
    Ok(FrameUniforms {
        screen_scale: [wf / (r - l), -hf / (t - b)],
        screen_offset: [-l * wf / (r - l), t * hf / (t - b)],
        resolution: [w, h],
        pixel_samples: [sx, sy],
        clipping: [near, far],
        filter_width: fw,
        perspective,
        projection_scale,
        // samples outside the image still reach edge pixels through the filter
        cull_margin: 0.5 * fw[0].max(fw[1]) + 1.0 + settings.hole_factor,
        hole_factor: settings.hole_factor,
        eye_splits: settings.eye_splits.min(64),
        bound_formula: match settings.bound {
            BoundFormula::BoundingBox => 0,
            BoundFormula::EdgeLength => 1,
        },
        single_dice_size: settings.single_dice_size as u32,
        queue_capacity: 0,
        num_patches,
        raster_pass: 0,
        num_workgroups: 1,
        filter_kind,
        capture_capacity: 0,
        aov: settings.aov as u32,
        named_spaces: 0,
        named_space_count: 0,
        patch_base: 0,
        patch_capacity: 0,
        point_base: 0,
        point_capacity: 0,
        subdiv_convert: 1,
        solid_capacity: 0,
        jitter: camera.jitter as u32,
        write_depth: 0,
        variable: 0,
        variable_name: 0,
        // one bucket: the whole image (gpu/buckets.rs sets each bucket's)
        tile_origin: [0, 0],
        tile_size: [w, h],
        window_origin: [0, 0],
        window_size: [w * sx, h * sy],
        record_offset: 0,
        point_offset: 0,
        batch_records: 0,
        pad_end: [0; 3],
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::*;

    fn flat_scene() -> Scene {
        let mut points = [[0.0; 3]; 16];
        for (i, p) in points.iter_mut().enumerate() {
            *p = [(i % 4) as f32, (i / 4) as f32, 5.0];
        }
        Scene {
            patches: vec![BezierPatch {
                points,
                attributes: 0,
                uv: [0.0, 1.0, 0.0, 1.0],
                st: None,
                cs: None,
                n: None,
                weights: None,
            }],
            attributes: vec![Attributes::default()],
            ..Default::default()
        }
    }

    #[test]
    fn raster_mapping_follows_the_screen_window() {
        let cam = Camera {
            jitter: true,
            resolution: [640, 480],
            ..Default::default()
        };
        let u = frame_uniforms(&cam, &RenderSettings::default(), 1).unwrap();
        // screen (-4/3, 1) is the top-left corner; (4/3, -1) the bottom-right
        let map = |x: f32, y: f32| {
            [
                x * u.screen_scale[0] + u.screen_offset[0],
                y * u.screen_scale[1] + u.screen_offset[1],
            ]
        };
        let tl = map(-4.0 / 3.0, 1.0);
        let br = map(4.0 / 3.0, -1.0);
        assert!((tl[0]).abs() < 1e-4 && tl[1].abs() < 1e-4, "{tl:?}");
        assert!(
            (br[0] - 640.0).abs() < 1e-3 && (br[1] - 480.0).abs() < 1e-3,
            "{br:?}"
        );
    }

    #[test]
    fn bad_input_is_an_error_not_a_panic() {
        let mut s = flat_scene();
        s.patches[0].points[3][1] = f32::NAN;
        assert!(scene_data(&s).is_err());
        let mut s = flat_scene();
        s.patches[0].attributes = 7;
        assert!(scene_data(&s).is_err());
        let cam = Camera {
            jitter: true,
            clipping: [1.0, 0.5],
            ..Default::default()
        };
        assert!(frame_uniforms(&cam, &RenderSettings::default(), 1).is_err());
        let cam = Camera {
            jitter: true,
            projection: Projection::Perspective { fov_degrees: 180.0 },
            ..Default::default()
        };
        assert!(frame_uniforms(&cam, &RenderSettings::default(), 1).is_err());
    }

    #[test]
    fn empty_scene_still_has_bindable_buffers() {
        let d = scene_data(&Scene::default()).unwrap();
        assert!(!d.patches.is_empty() && !d.materials.is_empty() && !d.lights.is_empty());
        assert!(d.initial_items.is_empty());
    }
}
