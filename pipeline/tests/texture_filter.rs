//! The WGSL texture sampler (`shaders/texture.wgsl`) against its f64 CPU
//! reference (`reyes_pipeline::texture`), on the GPU (lavapipe in CI): point,
//! isotropic, anisotropic and grazing footprints, blur, width, samples, the
//! filters, wrap across the edges, 1 to 4 channels and the three storage
//! formats, fill, a missing texture, environment() and shadow().
//!
//! Tolerance: 1e-4 relative to max(1, |value|). The GPU computes in f32
//! and the reference in f64 on the same packed texels, so they differ by
//! rounding only; queries keep away from the filter's discontinuities (tap
//! counts changing, the major axis of a near-round footprint with forced
//! taps, the poles of a lat-long map).

use glam::{DMat4, DVec3, DVec4};
use reyes_pipeline::gpu::context::GpuContext;
use reyes_pipeline::string_hash;
use reyes_pipeline::texture::{
    pack, pack_for, sample_environment, sample_shadow, sample_texture, PageCache, ShadowProjection,
    TexOpts, Texture, TextureBuffers,
};
use wgpu::util::DeviceExt;

const CONTEXT: &str = include_str!("../../shaderlibs/wgsl/context.wgsl");
const MATH: &str = include_str!("../../shaderlibs/wgsl/math.wgsl");
const TEXTURE: &str = include_str!("../shaders/texture.wgsl");

/// Words per query: s[4] t[4] dirs[12] blur[2] width[2] samples bias fill
/// filter name channel kind (0 texture, 1 environment, 2 shadow) pad.
const Q: usize = 32;

const ENTRY: &str = r#"
@group(0) @binding(0) var<storage, read> queries: array<u32>;
@group(0) @binding(1) var<storage, read_write> results: array<vec4<f32>>;
@group(0) @binding(3) var<storage, read_write> iterations: array<u32>;

fn qf(i: u32, k: u32) -> f32 {
    return bitcast<f32>(queries[i * 32u + k]);
}

fn qv(i: u32, k: u32) -> vec3<f32> {
    return vec3<f32>(qf(i, k), qf(i, k + 1u), qf(i, k + 2u));
}

@compute @workgroup_size(64)
fn main(@builtin(global_invocation_id) gid: vec3<u32>) {
    let i = gid.x;
    if i >= arrayLength(&results) {
        return;
    }
    var ctx: ShadingContext;
    let b = i * 32u;
    let opts = RslTexOpts(vec2<f32>(qf(i, 20u), qf(i, 21u)), vec2<f32>(qf(i, 22u), qf(i, 23u)),
                          qf(i, 24u), qf(i, 25u), qf(i, 26u), queries[b + 27u]);
    let name = queries[b + 28u];
    let channel = queries[b + 29u];
    let kind = queries[b + 30u];
    if kind == 0u {
        let st = RslQuad(vec4<f32>(qf(i, 0u), qf(i, 1u), qf(i, 2u), qf(i, 3u)),
                         vec4<f32>(qf(i, 4u), qf(i, 5u), qf(i, 6u), qf(i, 7u)));
        results[i] = rsl_texture(&ctx, name, channel, st, opts);
    } else {
        let d = RslDirQuad(qv(i, 8u), qv(i, 11u), qv(i, 14u), qv(i, 17u));
        if kind == 1u {
            results[i] = rsl_environment(&ctx, name, channel, d, opts);
        } else {
            results[i] = vec4<f32>(rsl_shadow(&ctx, name, channel, d, opts));
        }
    }
    iterations[i] = ctx.iterations;
}
"#;

#[derive(Clone, Copy, Debug)]
enum Lookup {
    Texture { s: [f32; 4], t: [f32; 4] },
    Environment([[f32; 3]; 4]),
    Shadow([[f32; 3]; 4]),
}

#[derive(Clone, Copy, Debug)]
struct Query {
    lookup: Lookup,
    name: &'static str,
    channel: u32,
    opts: TexOpts,
}

impl Query {
    fn words(&self) -> [u32; Q] {
        let mut w = [0u32; Q];
        let (kind, dirs) = match self.lookup {
            Lookup::Texture { s, t } => {
                for k in 0..4 {
                    w[k] = s[k].to_bits();
                    w[4 + k] = t[k].to_bits();
                }
                (0, [[0.0; 3]; 4])
            }
            Lookup::Environment(d) => (1, d),
            Lookup::Shadow(p) => (2, p),
        };
        for (k, d) in dirs.iter().enumerate() {
            for j in 0..3 {
                w[8 + 3 * k + j] = d[j].to_bits();
            }
        }
        let o = &self.opts;
        let f = [
            o.blur[0], o.blur[1], o.width[0], o.width[1], o.samples, o.bias, o.fill,
        ];
        for (k, x) in f.iter().enumerate() {
            w[20 + k] = x.to_bits();
        }
        w[27] = o.filter;
        w[28] = string_hash(self.name);
        w[29] = self.channel;
        w[30] = kind;
        w
    }

    fn reference(&self, b: &TextureBuffers) -> [f32; 4] {
        let name = string_hash(self.name);
        match self.lookup {
            Lookup::Texture { s, t } => sample_texture(b, name, self.channel, s, t, &self.opts),
            Lookup::Environment(d) => sample_environment(b, name, self.channel, d, &self.opts),
            Lookup::Shadow(p) => [sample_shadow(b, name, p, &self.opts); 4],
        }
    }
}

/// A small deterministic generator (tests must not depend on a seed file).
struct Rng(u64);

impl Rng {
    fn next(&mut self) -> f32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 40) as f32 / (1u64 << 24) as f32
    }
    fn range(&mut self, a: f32, b: f32) -> f32 {
        a + (b - a) * self.next()
    }
}

fn textures() -> Vec<Texture> {
    let make = |name: &str, w: u32, h: u32, c: u32, f: &dyn Fn(u32, u32, u32) -> f32| {
        let mut texels = Vec::new();
        for y in 0..h {
            for x in 0..w {
                for k in 0..c {
                    texels.push(f(x, y, k));
                }
            }
        }
        Texture::new(name, w, h, c, texels)
    };
    vec![
        // 8-bit RGB checkerboard of 4-texel checks, a colour per channel.
        make("checker", 64, 64, 3, &|x, y, k| {
            if (x / 4 + y / 4) % 2 == 0 {
                [1.0, 0.2, 0.6][k as usize]
            } else {
                [0.0, 0.8, 0.4][k as usize]
            }
        }),
        // 16-bit grey, odd sizes (so odd mip reductions).
        make("grey16", 37, 23, 1, &|x, y, _| {
            ((x * 1777 + y * 3331 + x * y * 13) % 65536) as f32 / 65535.0
        }),
        // Float RGBA beyond 0..1.
        make("float4", 16, 8, 4, &|x, y, k| {
            (x as f32 * 0.37 + y as f32 * 1.3 + k as f32).sin() * 3.0 + 0.5
        }),
        // 8-bit grey + alpha.
        make("ga", 5, 7, 2, &|x, y, k| {
            ((x * 40 + y * 17 + k * 100) % 256) as f32 / 255.0
        }),
        // A float lat-long map.
        make("env", 32, 16, 3, &|x, y, k| {
            ((x as f32 * 0.4).cos() + (y as f32 * 0.7).sin() * (k + 1) as f32) * 0.5 + 1.0
        }),
        shadow_texture(),
    ]
}

/// The render's camera in the shadow tests: the light's camera (at the
/// world's origin looking down +z) is elsewhere.
fn camera_to_world() -> DMat4 {
    DMat4::from_translation(DVec3::new(0.3, -0.2, 0.5))
}

/// A 24x16 shadow map seen from a 90° perspective light camera at the
/// origin: depths in multiples of 0.5 from 2 to 6 (so test depths can keep
/// away from them), a corner with nothing (infinity).
fn shadow_texture() -> Texture {
    let (w, h) = (24, 16);
    let mut depths = Vec::new();
    for y in 0..h {
        for x in 0..w {
            depths.push(if x + y < 4 {
                f32::INFINITY
            } else {
                2.0 + 0.5 * ((x * 7 + y * 3 + x * y) % 9) as f32
            });
        }
    }
    let screen = DMat4::from_cols(
        DVec4::new(1.0, 0.0, 0.0, 0.0),
        DVec4::new(0.0, 1.0, 0.0, 0.0),
        DVec4::new(0.0, 0.0, 1.0, 1.0),
        DVec4::new(0.0, 0.0, -1.0, 0.0),
    );
    let camera = ShadowProjection {
        world_to_camera: DMat4::IDENTITY,
        world_to_screen: screen,
    };
    Texture::shadow_map("shadow", w, h, depths, camera)
}

fn filters() -> [u32; 5] {
    [
        0,
        string_hash("box"),
        string_hash("triangle"),
        string_hash("disk"),
        string_hash("gaussian"),
    ]
}

/// A parallelogram footprint centred at (s, t): major axis `len` texels at
/// `angle`, minor axis len / ratio, in a `size`-texel texture.
fn footprint(s: f32, t: f32, len: f32, ratio: f32, angle: f32, size: [f32; 2]) -> Lookup {
    let (c, sn) = (angle.cos(), angle.sin());
    let a = [c * len / size[0], sn * len / size[1]];
    let m = len / ratio;
    let b = [-sn * m / size[0], c * m / size[1]];
    let s0 = s - 0.5 * (a[0] + b[0]);
    let t0 = t - 0.5 * (a[1] + b[1]);
    Lookup::Texture {
        s: [s0, s0 + a[0], s0 + a[0] + b[0], s0 + b[0]],
        t: [t0, t0 + a[1], t0 + a[1] + b[1], t0 + b[1]],
    }
}

/// 300 random footprints in each texture of `names` (name, size,
/// channels): point, isotropic, anisotropic and grazing, every filter,
/// blur, width and samples, across the edges.
fn footprint_queries(names: &[(&'static str, [f32; 2], u32)], rng: &mut Rng) -> Vec<Query> {
    let mut out = Vec::new();
    let o = TexOpts::default();
    for &(name, size, channels) in names {
        for i in 0..300 {
            let s = rng.range(-2.0, 3.0);
            let t = rng.range(-2.0, 3.0);
            // Point, isotropic, anisotropic (ratio 2..8 with taps in
            // between the integers), grazing (ratio 20..200).
            let (len, ratio) = match i % 5 {
                0 => (0.0, 1.0),
                1 => (rng.range(0.2, 40.0), 1.0),
                2 => (rng.range(0.5, 20.0), rng.range(2.2, 2.8)),
                3 => (rng.range(2.0, 60.0), rng.range(5.2, 7.8)),
                _ => (rng.range(10.0, 300.0), rng.range(20.0, 200.0)),
            };
            let angle = rng.range(0.0, std::f32::consts::TAU);
            let mut opts = TexOpts {
                filter: filters()[i % 5],
                fill: 0.7,
                ..o
            };
            match (i / 5) % 6 {
                1 => opts.blur = [rng.range(0.0, 0.2), rng.range(0.0, 0.2)],
                2 => opts.width = [rng.range(0.0, 3.0), rng.range(0.0, 3.0)],
                3 if ratio > 1.0 => opts.samples = rng.range(1.0, 16.0).floor() + 0.5,
                _ => {}
            }
            out.push(Query {
                lookup: footprint(s, t, len, ratio, angle, size),
                name,
                channel: (i as u32 / 30) % (channels + 1),
                opts,
            });
        }
    }
    out
}

fn queries() -> Vec<Query> {
    let o = TexOpts::default();
    let names: [(&str, [f32; 2], u32); 4] = [
        ("checker", [64.0, 64.0], 3),
        ("grey16", [37.0, 23.0], 1),
        ("float4", [16.0, 8.0], 4),
        ("ga", [5.0, 7.0], 2),
    ];
    let mut rng = Rng(0x5eed_7e57);
    let mut out = footprint_queries(&names, &mut rng);
    // Wrap across the edges (s and t near 0/1 and negative).
    for (s, t) in [(0.0, 0.0), (1.0, 1.0), (-0.01, 0.995), (0.999, -3.0005)] {
        for name in ["checker", "float4", "grey16"] {
            out.push(Query {
                lookup: Lookup::Texture {
                    s: [s - 0.02, s + 0.02, s + 0.02, s - 0.02],
                    t: [t - 0.01, t - 0.01, t + 0.01, t + 0.01],
                },
                name,
                channel: 0,
                opts: o,
            });
        }
    }
    // Shadow lookups: points of the light's frustum (some off the map or
    // behind the light), footprints from a point to many texels, samples,
    // blur, bias, width; depths less bias kept 0.02 from the map's steps.
    let to_current = camera_to_world().inverse();
    let mut made = 0;
    while made < 400 {
        let z = rng.range(-0.5, 8.0);
        let centre = [rng.range(-1.2, 1.2) * z, rng.range(-1.2, 1.2) * z, z];
        let size = match made % 4 {
            0 => 0.0,
            1 => rng.range(0.001, 0.02),
            2 => rng.range(0.02, 0.3),
            _ => rng.range(0.3, 1.5),
        } * z.abs().max(0.5);
        let mut opts = TexOpts {
            samples: [1.0, 4.0, 16.0, 64.0, 7.0, 100.0][made % 6],
            bias: if made % 3 == 0 {
                0.0
            } else {
                rng.range(0.0, 0.3)
            },
            ..o
        };
        match (made / 6) % 4 {
            1 => opts.blur = [rng.range(0.0, 0.1), rng.range(0.0, 0.1)],
            2 => opts.width = [rng.range(0.0, 3.0), rng.range(0.0, 3.0)],
            _ => {}
        }
        let d = z - opts.bias;
        if ((d * 2.0) - (d * 2.0).round()).abs() < 0.04 {
            continue;
        }
        let angle = rng.range(0.0, std::f32::consts::TAU);
        let (u, v) = (
            [angle.cos(), angle.sin(), 0.1],
            [-angle.sin(), angle.cos(), -0.1],
        );
        let corner = |a: f32, b: f32| {
            let w = [0, 1, 2].map(|j| centre[j] + size * (a * u[j] + b * v[j]));
            let c = to_current.transform_point3(DVec3::from(w.map(f64::from)));
            [c.x as f32, c.y as f32, c.z as f32]
        };
        out.push(Query {
            lookup: Lookup::Shadow([
                corner(-0.5, -0.5),
                corner(0.5, -0.5),
                corner(0.5, 0.5),
                corner(-0.5, 0.5),
            ]),
            name: "shadow",
            channel: 0,
            opts,
        });
        made += 1;
    }
    // A missing texture: fill everywhere; shadow(): 0.
    for lookup in [
        Lookup::Texture {
            s: [0.5; 4],
            t: [0.5; 4],
        },
        Lookup::Environment([[0.0, 1.0, 0.0]; 4]),
        Lookup::Shadow([[0.0, 0.0, 3.0]; 4]),
    ] {
        out.push(Query {
            lookup,
            name: "no such texture",
            channel: 0,
            opts: TexOpts { fill: 0.25, ..o },
        });
    }
    // Environment: directions away from the poles, small and large
    // footprints, the seam at +x.
    for i in 0..200 {
        let lon = rng.range(-3.2, 3.2);
        let lat = rng.range(-1.0, 1.0);
        let dir = |lon: f32, lat: f32| [lon.cos() * lat.cos(), lon.sin() * lat.cos(), lat.sin()];
        let (dl, dt) = match i % 3 {
            0 => (0.0, 0.0),
            1 => (rng.range(0.001, 0.05), rng.range(0.001, 0.05)),
            _ => (rng.range(0.05, 0.4), rng.range(0.001, 0.02)),
        };
        let lon = if i % 10 == 0 { 0.0 } else { lon };
        let scale = rng.range(0.5, 3.0);
        let d = [
            dir(lon - dl, lat - dt),
            dir(lon + dl, lat - dt),
            dir(lon + dl, lat + dt),
            dir(lon - dl, lat + dt),
        ]
        .map(|v| v.map(|x| x * scale));
        out.push(Query {
            lookup: Lookup::Environment(d),
            name: "env",
            channel: (i % 4) as u32,
            opts: TexOpts {
                filter: filters()[i % 5],
                blur: if i % 7 == 0 { [0.05, 0.02] } else { [0.0; 2] },
                ..o
            },
        });
    }
    out
}

/// What the pipeline provides to context.wgsl and math.wgsl besides the
/// textures: `rsl_params` (unused here, so not bound), primitive variables
/// (none) and spaces.
const PARAMS: &str = "
@group(0) @binding(2) var<storage, read> rsl_params: array<u32>;
fn rsl_primvar(word: u32, value: f32) -> f32 {
    return value;
}
fn rsl_primvar3(word: u32, value: vec3<f32>) -> vec3<f32> {
    return value;
}
fn rsl_space_matrix(ctx: ptr<function, ShadingContext>, space: u32) -> mat4x4<f32> {
    return mat4x4<f32>(vec4<f32>(1.0, 0.0, 0.0, 0.0), vec4<f32>(0.0, 1.0, 0.0, 0.0),
                       vec4<f32>(0.0, 0.0, 1.0, 0.0), vec4<f32>(0.0, 0.0, 0.0, 1.0));
}
fn rsl_shadow_default_bias(ctx: ptr<function, ShadingContext>) -> f32 {
    return 0.0;
}
";

fn module_source(entry: &str) -> String {
    format!("{CONTEXT}\n{MATH}\n{PARAMS}\n{TEXTURE}\n{entry}")
}

#[test]
fn texture_wgsl_validates_with_naga() {
    for (what, text) in [
        ("texture.wgsl", module_source("")),
        ("test entry", module_source(ENTRY)),
    ] {
        reyes_pipeline::gpu::validate::validate_text(
            what,
            &text,
            naga::valid::Capabilities::empty(),
        )
        .unwrap_or_else(|e| panic!("{e}"));
    }
    // The bindings the pipeline relies on.
    for decl in [
        "@group(0) @binding(16) var<storage, read> texture_table: array<u32>;",
        "@group(0) @binding(17) var<storage, read> texture_texels: array<u32>;",
    ] {
        assert!(TEXTURE.contains(decl), "{decl}");
    }
}

/// The results and each lookup's `ctx.iterations`.
fn run_gpu(buffers: &TextureBuffers, queries: &[Query]) -> (Vec<[f32; 4]>, Vec<u32>) {
    let (values, counts, _) = run_gpu_paged(buffers, queries);
    (values, counts)
}

/// [`run_gpu`], and the bits of the pages the lookups touched.
fn run_gpu_paged(
    buffers: &TextureBuffers,
    queries: &[Query],
) -> (Vec<[f32; 4]>, Vec<u32>, Vec<u32>) {
    let ctx = GpuContext::new(&GpuContext::instance(), None).expect("a Vulkan adapter");
    let device = &ctx.device;
    let words: Vec<u32> = queries.iter().flat_map(|q| q.words()).collect();
    let storage = |label: &str, data: &[u32]| {
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents: bytemuck::cast_slice(data),
            usage: wgpu::BufferUsages::STORAGE,
        })
    };
    let table = storage("texture table", &buffers.table);
    let texels = storage("texture texels", &buffers.texels);
    let query_buf = storage("queries", &words);
    let bitmap_words = buffers.paged.as_ref().map_or(1, |p| p.bitmap_words());
    let pages = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
        label: Some("pages touched"),
        contents: bytemuck::cast_slice(&vec![0u32; bitmap_words]),
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
    });
    let size = (queries.len() * 16) as u64;
    let results = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("results"),
        size,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let counts = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("iterations"),
        size: size / 4,
        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let readback = device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("readback"),
        size: size + size / 4 + bitmap_words as u64 * 4,
        usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        mapped_at_creation: false,
    });
    let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
        label: Some("texture test"),
        source: wgpu::ShaderSource::Wgsl(module_source(ENTRY).into()),
    });
    let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
        label: Some("texture test"),
        layout: None,
        module: &module,
        entry_point: Some("main"),
        compilation_options: Default::default(),
        cache: None,
    });
    let entries: Vec<wgpu::BindGroupEntry> = [
        (0, &query_buf),
        (1, &results),
        (3, &counts),
        (16, &table),
        (17, &texels),
        (32, &pages),
    ]
    .into_iter()
    .map(|(binding, b)| wgpu::BindGroupEntry {
        binding,
        resource: b.as_entire_binding(),
    })
    .collect();
    let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
        label: Some("texture test"),
        layout: &pipeline.get_bind_group_layout(0),
        entries: &entries,
    });
    let mut enc = device.create_command_encoder(&Default::default());
    {
        let mut pass = enc.begin_compute_pass(&wgpu::ComputePassDescriptor {
            label: Some("texture test"),
            timestamp_writes: None,
        });
        pass.set_pipeline(&pipeline);
        pass.set_bind_group(0, &bind, &[]);
        pass.dispatch_workgroups((queries.len() as u32).div_ceil(64), 1, 1);
    }
    enc.copy_buffer_to_buffer(&results, 0, &readback, 0, size);
    enc.copy_buffer_to_buffer(&counts, 0, &readback, size, size / 4);
    enc.copy_buffer_to_buffer(
        &pages,
        0,
        &readback,
        size + size / 4,
        bitmap_words as u64 * 4,
    );
    ctx.queue.submit([enc.finish()]);
    let flat: Vec<u32> = ctx.read_buffer_as(&readback).expect("readback");
    let (values, rest) = flat.split_at(queries.len() * 4);
    let (counts, touched) = rest.split_at(queries.len());
    let values = values
        .chunks_exact(4)
        .map(|c| [0, 1, 2, 3].map(|k| f32::from_bits(c[k])))
        .collect();
    (values, counts.to_vec(), touched.to_vec())
}

#[test]
fn texture_gpu_matches_cpu_reference() {
    let buffers = pack(&textures(), camera_to_world());
    let queries = queries();
    let (gpu, iterations) = run_gpu(&buffers, &queries);
    assert_eq!(gpu.len(), queries.len());
    // Worst relative error of texture(), environment() and shadow() lookups.
    let mut worst = [(0.0f32, 0usize); 3];
    let mut failures = Vec::new();
    for (i, (q, g)) in queries.iter().zip(&gpu).enumerate() {
        let r = q.reference(&buffers);
        let kind = match q.lookup {
            Lookup::Texture { .. } => 0,
            Lookup::Environment(_) => 1,
            Lookup::Shadow(_) => 2,
        };
        for k in 0..4 {
            let err = (g[k] - r[k]).abs() / r[k].abs().max(1.0);
            if err.is_nan() || err > 1e-4 {
                failures.push(format!("query {i} {q:?}: gpu {g:?} cpu {r:?}"));
                break;
            }
            if err > worst[kind].0 {
                worst[kind] = (err, i);
            }
        }
    }
    eprintln!(
        "{} lookups; worst relative error: texture {:.2e} (query {}), environment {:.2e} (query {}), shadow {:.2e} (query {})",
        queries.len(),
        worst[0].0,
        worst[0].1,
        worst[1].0,
        worst[1].1,
        worst[2].0,
        worst[2].1
    );
    assert!(
        failures.is_empty(),
        "{} of {} lookups differ:\n{}",
        failures.len(),
        queries.len(),
        failures[..failures.len().min(10)].join("\n")
    );
    // The shadow lookups are not all one answer: lit, shadowed and partly.
    let shadows: Vec<f32> = queries
        .iter()
        .zip(&gpu)
        .filter(|(q, _)| matches!(q.lookup, Lookup::Shadow(_)) && q.name == "shadow")
        .map(|(_, g)| g[0])
        .collect();
    let lit = shadows.iter().filter(|&&v| v == 0.0).count();
    let dark = shadows.iter().filter(|&&v| v == 1.0).count();
    let partly = shadows.len() - lit - dark;
    eprintln!("shadow lookups: {lit} lit, {dark} shadowed, {partly} partly");
    assert!(
        lit > 40 && dark > 40 && partly > 40,
        "{lit} {dark} {partly}"
    );
    // The fixed cases: missing texture and shadow.
    let n = queries.len();
    let missing = &gpu[n - 203..n - 200];
    assert_eq!(missing[0], [0.25; 4]);
    assert_eq!(missing[1], [0.25; 4]);
    assert_eq!(missing[2], [0.0; 4]);
    // Loop iterations reach ctx.iterations: the records searched (6 when
    // missing), and the most taps and channels when found.
    assert_eq!(iterations[n - 203..n - 200], [6, 6, 6]);
    assert_eq!(iterations[0], 1 + 16 + 4); // "checker", the first texture
    assert_eq!(iterations[n - 1], 5 + 16 + 4); // "env", the last
}

/// Textures larger than a page: an 8-bit RGB one (one word a texel: pages
/// of 64 x 128) and a float RGBA one (two words: 64 x 64), both with odd
/// sizes, so their levels end in partial pages.
fn large_textures() -> Vec<Texture> {
    let mut out = textures();
    let mut add = |name: &str, w: u32, h: u32, c: u32, f: &dyn Fn(u32, u32, u32) -> f32| {
        let mut texels = Vec::new();
        for y in 0..h {
            for x in 0..w {
                for k in 0..c {
                    texels.push(f(x, y, k));
                }
            }
        }
        out.push(Texture::new(name, w, h, c, texels));
    };
    add("big8", 301, 203, 3, &|x, y, k| {
        ((x * 7 + y * 13 + k * 91 + (x / 9) * (y / 5)) % 256) as f32 / 255.0
    });
    add("bigf", 203, 151, 4, &|x, y, k| {
        (x as f32 * 0.11 + y as f32 * 0.23 + k as f32).sin() * 2.0 + 0.3
    });
    out
}

fn same_bits(a: &[[f32; 4]], b: &[[f32; 4]]) -> usize {
    assert_eq!(a.len(), b.len());
    a.iter()
        .zip(b)
        .filter(|(x, y)| x.map(f32::to_bits) != y.map(f32::to_bits))
        .count()
}

#[test]
fn paged_textures_give_the_bits_of_whole_ones_once_their_pages_are_loaded() {
    let textures = large_textures();
    let whole = pack(&textures, camera_to_world());
    assert!(whole.paged.is_none());
    // a texture memory smaller than the whole texels pages the large two
    let memory = whole.texels.len() as u64 * 4 - 4;
    let (mut paged, notes) = pack_for(&textures, camera_to_world(), memory);
    assert!(notes.is_empty(), "{notes:?}");
    let p = paged.paged.clone().expect("paged");
    // big8: levels 301x203 (5x2 pages), 150x101 (3x1), 75x50 (2x1), then
    // whole; bigf: 203x151 (4x3), 101x75 (2x2), then whole
    assert_eq!(p.pages(), 10 + 3 + 2 + 12 + 4);
    assert!(p.slots >= 16 && u64::from(p.slots) * 32768 + u64::from(p.atlas_start) * 4 <= memory);
    let names = [("big8", [301.0, 203.0], 3), ("bigf", [203.0, 151.0], 4)];
    let mut queries = footprint_queries(&names, &mut Rng(0x9a6e_d000));
    queries.extend(footprint_queries(
        &[("checker", [64.0, 64.0], 3)],
        &mut Rng(7),
    ));
    let (want, _) = run_gpu(&whole, &queries);

    // Nothing resident: the lookups give the tail levels' texels, as the
    // CPU reference does, and mark the pages they touched.
    let (first, _, touched) = run_gpu_paged(&paged, &queries);
    let mut failures = 0;
    for (q, g) in queries.iter().zip(&first) {
        let r = q.reference(&paged);
        let err = (0..4).map(|k| (g[k] - r[k]).abs() / r[k].abs().max(1.0));
        if err.clone().any(f32::is_nan) || err.fold(0.0, f32::max) > 1e-4 {
            failures += 1;
        }
    }
    assert_eq!(
        failures, 0,
        "lookups without their pages differ from the CPU reference"
    );
    let marked = touched.iter().map(|w| w.count_ones()).sum::<u32>();
    assert!(
        marked > 8 && marked as usize <= p.pages(),
        "{marked} pages touched"
    );
    assert!(
        same_bits(&first, &want) > 100,
        "the tail alone gave the whole texture's bits"
    );

    // Every touched page loaded (the atlas holds them all here): the same
    // lookups give the bits of the whole textures, and touch no new page.
    let mut all = p.clone();
    all.slots = all.pages() as u32;
    paged.paged = Some(all.clone());
    let mut cache = PageCache::new(&all);
    let admitted = cache.admit(&all, &touched);
    assert_eq!(admitted.loaded.len(), marked as usize);
    assert!(!admitted.overfull);
    cache.apply(&mut paged);
    let (second, _, touched_again) = run_gpu_paged(&paged, &queries);
    assert_eq!(touched_again, touched);
    assert_eq!(
        same_bits(&second, &want),
        0,
        "lookups differ from the whole textures'"
    );
    for (q, g) in queries.iter().zip(&second) {
        assert_eq!(q.reference(&paged), q.reference(&whole), "{q:?}");
        let r = q.reference(&whole);
        assert!(
            (0..4).all(|k| (g[k] - r[k]).abs() <= 1e-4 * r[k].abs().max(1.0)),
            "{q:?}"
        );
    }
}
