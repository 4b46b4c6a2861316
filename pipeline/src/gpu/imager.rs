//! The imager pass: an RSL imager shader ([`ImagerProgram`]) run over a
//! frame's final pixels on the GPU (`shaders/imager.wgsl`), after the
//! render and before exposure and quantization (RISpec's order). The
//! image goes up in bands of rows that fit one storage binding, each band
//! a dispatch of 16x16-pixel workgroups (one grid each), and comes back.

use super::upload_shading::{frame_lookups, screen_to_ndc};
use super::{RenderError, Renderer};
use crate::shading::ImagerProgram;
use crate::{Image, Scene};
use bytemuck::{Pod, Zeroable};
use reyes_shaderlibs::abi::STANDARD_SPACES;
use std::fmt::Write;
use wgpu::util::DeviceExt;

const GLUE: &str = include_str!("../../shaders/imager.wgsl");

/// `ImagerBand` of imager.wgsl.
#[repr(C)]
#[derive(Clone, Copy, Debug, Pod, Zeroable)]
struct ImagerBand {
    spaces: [[[f32; 4]; 4]; 4],
    width: u32,
    rows: u32,
    row0: u32,
    table: u32,
    loop_limit: u32,
    pad: [u32; 3],
}

/// What the pass saw: shading points whose loop it cut at the loop budget,
/// and the cut loop's `file:line:col` (the largest index).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ImagerReport {
    pub loop_cuts: u32,
    pub cut_loop: Option<String>,
}

/// The WGSL module of `program`: the runtime library, the space names,
/// the pass's glue and the shader.
pub fn module_source(program: &ImagerProgram) -> String {
    let mut out = if program.runtime.is_empty() {
        super::link::builtin_runtime()
    } else {
        program.runtime.clone()
    };
    out.push_str("\n// ---- space names\n");
    for (name, constant) in STANDARD_SPACES {
        let _ = writeln!(
            out,
            "const {constant}: u32 = {:#010x}u;",
            crate::shading::string_hash(name)
        );
    }
    let _ = writeln!(
        out,
        "const IMAGER_WRITES_ALPHA: bool = {};\nconst IMAGER_WRITES_OI: bool = {};",
        program.writes_alpha, program.writes_oi
    );
    out.push_str("// ---- imager.wgsl\n");
    out.push_str(&GLUE.replace("IMAGER_ENTRY", &program.code.entry));
    out.push_str("\n// ---- texture.wgsl\n");
    out.push_str(super::link::TEXTURE_WGSL);
    out.push_str("\n// ---- lookup_table.wgsl\n");
    out.push_str(super::link::LOOKUP_TABLE_WGSL);
    out.push_str("\n// ---- the imager shader\n");
    out.push_str(&program.code.wgsl);
    out
}

impl Renderer {
    /// Runs `program` over `image` (premultiplied RGBA, a frame of
    /// `scene`, whose camera and options its space and option lookups
    /// read).
    pub fn run_imager(
        &mut self,
        scene: &Scene,
        program: &ImagerProgram,
        image: &mut Image,
    ) -> Result<ImagerReport, RenderError> {
        // bands of whole 16-row grids within one binding
        let row_bytes = u64::from(image.width.max(1)) * 16;
        let fit = (self.ctx.max_binding_bytes() / row_bytes / 16 * 16).max(16);
        let rows = fit.min(u64::from(image.height).div_ceil(16) * 16) as u32;
        self.run_imager_in_bands(scene, program, image, rows)
    }

    /// [`Renderer::run_imager`] in bands of `band_rows` rows (a multiple
    /// of 16 whose pixels fit one binding).
    pub fn run_imager_in_bands(
        &mut self,
        scene: &Scene,
        program: &ImagerProgram,
        image: &mut Image,
        band_rows: u32,
    ) -> Result<ImagerReport, RenderError> {
        let ctx = &self.ctx;
        let device = &ctx.device;
        let (width, height) = (image.width, image.height);
        if width == 0 || height == 0 {
            return Ok(ImagerReport::default());
        }
        let mut params = program.params.clone();
        let table = params.len() as u32;
        params.extend(frame_lookups(&scene.camera, &scene.option_lookups));
        let screen = scene.camera.to_screen();
        let (ndc, raster) = screen_to_ndc(&scene.camera);
        let f32m = |m: glam::DMat4| m.to_cols_array_2d().map(|c| c.map(|x| x as f32));
        let spaces = [
            scene.spaces.world_to_camera,
            f32m(screen.inverse()),
            f32m((ndc * screen).inverse()),
            f32m((raster * ndc * screen).inverse()),
        ];
        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("imager"),
            source: wgpu::ShaderSource::Wgsl(module_source(program).into()),
        });
        // an explicit layout: the automatic one drops what the shader
        // does not use (the status of a shader without loops)
        let entry = |binding: u32, ty: wgpu::BufferBindingType| wgpu::BindGroupLayoutEntry {
            binding,
            visibility: wgpu::ShaderStages::COMPUTE,
            ty: wgpu::BindingType::Buffer {
                ty,
                has_dynamic_offset: false,
                min_binding_size: None,
            },
            count: None,
        };
        let storage = |read_only| wgpu::BufferBindingType::Storage { read_only };
        let bind_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("imager"),
            entries: &[
                entry(0, storage(true)),
                entry(1, storage(false)),
                entry(2, storage(true)),
                entry(3, storage(false)),
                entry(16, storage(true)),
                entry(17, storage(true)),
                entry(32, storage(false)),
            ],
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("imager"),
            bind_group_layouts: &[Some(&bind_layout)],
            immediate_size: 0,
        });
        let pipeline = device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
            label: Some("imager"),
            layout: Some(&layout),
            module: &module,
            entry_point: Some("imager_main"),
            compilation_options: Default::default(),
            cache: None,
        });
        let invalid = pollster::block_on(scope.pop());
        if let Some(e) = invalid {
            return Err(RenderError::Device(format!(
                "imager shader {:?} did not build on this device: {e}",
                program.code.name
            )));
        }
        let band_rows = band_rows.div_ceil(16).max(1) * 16;
        let row_bytes = u64::from(width) * 16;
        let band_bytes = u64::from(band_rows) * row_bytes;
        let usage = wgpu::BufferUsages::STORAGE
            | wgpu::BufferUsages::COPY_DST
            | wgpu::BufferUsages::COPY_SRC;
        let pixels = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("imager pixels"),
            size: band_bytes,
            usage,
            mapped_at_creation: false,
        });
        let readback = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("imager read-back"),
            size: band_bytes,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        let params_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("imager params"),
            contents: bytemuck::cast_slice(&params),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let status = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("imager status"),
            contents: bytemuck::cast_slice(&[0u32; 2]),
            usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
        });
        let status_back = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("imager status read-back"),
            size: 8,
            usage: wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
            mapped_at_creation: false,
        });
        // the scene's textures, whole or made smaller within one binding
        // (the imager does not page them)
        let (textures, _) = crate::texture::pack_within(
            &scene.textures,
            scene.spaces.camera_to_world(),
            ctx.max_binding_bytes(),
        );
        let words = |v: &[u32]| if v.is_empty() { vec![0] } else { v.to_vec() };
        let table_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("imager texture table"),
            contents: bytemuck::cast_slice(&words(&textures.table)),
            usage: wgpu::BufferUsages::STORAGE,
        });
        let texels_buf = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some("imager texels"),
            contents: bytemuck::cast_slice(&words(&textures.texels)),
            usage: wgpu::BufferUsages::STORAGE,
        });
        // the imager's textures are never paged (made smaller instead): the
        // page bits it binds stay unused
        let pages_buf = device.create_buffer(&wgpu::BufferDescriptor {
            label: Some("imager texture pages"),
            size: 4,
            usage: wgpu::BufferUsages::STORAGE,
            mapped_at_creation: false,
        });
        let loop_limit = if ctx.is_cpu() { 12_000 } else { 1 << 24 };
        let floats_per_row = width as usize * 4;
        let mut row0 = 0u32;
        while row0 < height {
            let rows = band_rows.min(height - row0);
            let range = row0 as usize * floats_per_row..(row0 + rows) as usize * floats_per_row;
            ctx.queue
                .write_buffer(&pixels, 0, bytemuck::cast_slice(&image.rgba[range.clone()]));
            let uniform = ImagerBand {
                spaces,
                width,
                rows,
                row0,
                table,
                loop_limit,
                pad: [0; 3],
            };
            let band = device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
                label: Some("imager band"),
                contents: bytemuck::bytes_of(&uniform),
                usage: wgpu::BufferUsages::STORAGE,
            });
            let bind = device.create_bind_group(&wgpu::BindGroupDescriptor {
                label: Some("imager"),
                layout: &bind_layout,
                entries: &[
                    wgpu::BindGroupEntry {
                        binding: 0,
                        resource: params_buf.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 1,
                        resource: pixels.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 2,
                        resource: band.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 3,
                        resource: status.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 16,
                        resource: table_buf.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 17,
                        resource: texels_buf.as_entire_binding(),
                    },
                    wgpu::BindGroupEntry {
                        binding: 32,
                        resource: pages_buf.as_entire_binding(),
                    },
                ],
            });
            let mut enc = device.create_command_encoder(&Default::default());
            {
                let mut pass = enc.begin_compute_pass(&Default::default());
                pass.set_pipeline(&pipeline);
                pass.set_bind_group(0, &bind, &[]);
                pass.dispatch_workgroups(width.div_ceil(16), rows.div_ceil(16), 1);
            }
            let bytes = u64::from(rows) * row_bytes;
            enc.copy_buffer_to_buffer(&pixels, 0, &readback, 0, bytes);
            ctx.queue.submit([enc.finish()]);
            let back: Vec<f32> = ctx.read_buffer_as(&readback)?;
            image.rgba[range.clone()].copy_from_slice(&back[..range.len()]);
            row0 += rows;
        }
        let mut enc = device.create_command_encoder(&Default::default());
        enc.copy_buffer_to_buffer(&status, 0, &status_back, 0, 8);
        ctx.queue.submit([enc.finish()]);
        let s: Vec<u32> = ctx.read_buffer_as(&status_back)?;
        ctx.take_error()?;
        Ok(ImagerReport {
            loop_cuts: s[0],
            cut_loop: s[1]
                .checked_sub(1)
                .and_then(|i| program.code.loops.get(i as usize).cloned()),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::shading::{ShaderCode, ShaderKind};

    /// The pass's module validates with an empty imager, and has no
    /// uniform buffer (lavapipe would compile it anew for every band).
    #[test]
    fn imager_module_validates_without_uniform_buffers() {
        let program = ImagerProgram {
            code: ShaderCode {
                name: "empty".into(),
                kind: ShaderKind::Imager,
                entry: "sh_empty".into(),
                wgsl: "fn sh_empty(ctx: ptr<function, ShadingContext>, base: u32) {}\n".into(),
                params: Vec::new(),
                param_words: 0,
                globals_read: Vec::new(),
                needs_derivatives: false,
                source_hash: String::new(),
                loops: Vec::new(),
                messages: Vec::new(),
                attributes: Vec::new(),
            },
            params: Vec::new(),
            runtime: String::new(),
            writes_alpha: false,
            writes_oi: false,
        };
        use super::super::validate::{uniform_buffers, validate_text};
        let text = module_source(&program);
        let module = validate_text("imager", &text, naga::valid::Capabilities::empty())
            .unwrap_or_else(|e| panic!("{e}"));
        assert!(uniform_buffers(&module).is_empty());
    }
}
