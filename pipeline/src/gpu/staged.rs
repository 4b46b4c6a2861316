//! Scene arrays the frame copies from, batch by batch (`gpu::batches`):
//! on the GPU where they fit one binding, else in mappable memory
//! (`MAP_WRITE` buffers, filled once when the scene is prepared). Either
//! way a batch's range reaches the frame's pools by a copy the GPU does,
//! so a frame uploads nothing from the CPU.
//!
//! Where mappable memory lives is the driver's choice: host memory on
//! most devices, but wgpu asks for host-visible memory on the card first,
//! which devices that map all of their memory to the host (resizable BAR)
//! give. So [`Staged::gpu_bytes`] counts such arrays as none, and the
//! scene's GPU bytes reported for them may be low there.

use super::context::GpuContext;
use super::RenderError;
use wgpu::util::DeviceExt;

/// The most bytes one host chunk holds (well under any device's largest
/// buffer; a multiple of the copy alignment).
const HOST_CHUNK_BYTES: u64 = 256 << 20;

/// One scene array, in one GPU buffer or in host chunks.
pub struct Staged {
    chunks: Vec<wgpu::Buffer>,
    chunk_bytes: u64,
    len: u64,
    host: bool,
}

impl Staged {
    /// `bytes` (a multiple of 4 long) on the GPU if it fits `max` bytes,
    /// else in host chunks.
    pub fn new(
        ctx: &GpuContext,
        label: &str,
        bytes: &[u8],
        max: u64,
    ) -> Result<Staged, RenderError> {
        let chunk = HOST_CHUNK_BYTES.min(ctx.limits.max_buffer_size);
        Staged::with_chunks(ctx, label, bytes, max, chunk)
    }

    /// [`Staged::new`] with host chunks of at most `chunk_bytes` (rounded
    /// down to a multiple of 4, at least 4).
    pub fn with_chunks(
        ctx: &GpuContext,
        label: &str,
        bytes: &[u8],
        max: u64,
        chunk_bytes: u64,
    ) -> Result<Staged, RenderError> {
        let len = bytes.len() as u64;
        if len <= max {
            // storage bindings may not be empty
            let contents: &[u8] = if bytes.is_empty() { &[0; 16] } else { bytes };
            let buffer = ctx
                .device
                .create_buffer_init(&wgpu::util::BufferInitDescriptor {
                    label: Some(label),
                    contents,
                    usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_SRC,
                });
            return Ok(Staged {
                chunks: vec![buffer],
                chunk_bytes: len.max(1),
                len,
                host: false,
            });
        }
        let chunk_bytes = (chunk_bytes & !3).max(4);
        let mut chunks = Vec::new();
        for part in bytes.chunks(chunk_bytes as usize) {
            let b = ctx.device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: part.len() as u64,
                usage: wgpu::BufferUsages::MAP_WRITE | wgpu::BufferUsages::COPY_SRC,
                mapped_at_creation: true,
            });
            b.slice(..)
                .get_mapped_range_mut()
                .map_err(|e| RenderError::Device(format!("{label} in host memory: {e}")))?
                .copy_from_slice(part);
            b.unmap();
            chunks.push(b);
        }
        Ok(Staged {
            chunks,
            chunk_bytes,
            len,
            host: true,
        })
    }

    /// Whether it is in host memory.
    pub fn on_host(&self) -> bool {
        self.host
    }

    /// The bytes it takes on the GPU (none when on the host).
    pub fn gpu_bytes(&self) -> u64 {
        if self.host {
            0
        } else {
            self.chunks[0].size()
        }
    }

    /// Records the copy of bytes `offset..offset + size` (multiples of 4)
    /// to `dst` at `dst_offset`, one copy per chunk it spans.
    pub fn copy_to(
        &self,
        enc: &mut wgpu::CommandEncoder,
        offset: u64,
        size: u64,
        dst: &wgpu::Buffer,
        dst_offset: u64,
    ) {
        let end = (offset + size).min(self.len);
        let mut at = offset;
        while at < end {
            let chunk = (at / self.chunk_bytes) as usize;
            let within = at % self.chunk_bytes;
            let n = (self.chunk_bytes - within).min(end - at);
            enc.copy_buffer_to_buffer(
                &self.chunks[chunk],
                within,
                dst,
                dst_offset + (at - offset),
                n,
            );
            at += n;
        }
    }
}
