//! `gpu::staged`: a scene array kept in host chunks reaches a GPU buffer
//! by copies the GPU does, byte for byte, for ranges within one chunk and
//! across several, as the same array kept on the GPU does.

use reyes_pipeline::gpu::context::GpuContext;
use reyes_pipeline::gpu::staged::Staged;

fn copy_back(ctx: &GpuContext, staged: &Staged, offset: u64, size: u64) -> Vec<u32> {
    let dst = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("destination"),
        size: size + 8,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::COPY_SRC,
        mapped_at_creation: false,
    });
    let back = ctx.device.create_buffer(&wgpu::BufferDescriptor {
        label: Some("read-back"),
        size: size + 8,
        usage: wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
        mapped_at_creation: false,
    });
    let mut enc = ctx.device.create_command_encoder(&Default::default());
    // at an offset in the destination, as a batch's items would not be
    staged.copy_to(&mut enc, offset, size, &dst, 8);
    enc.copy_buffer_to_buffer(&dst, 0, &back, 0, size + 8);
    ctx.queue.submit([enc.finish()]);
    let words: Vec<u32> = ctx.read_buffer_as(&back).expect("read-back");
    words[2..].to_vec()
}

#[test]
fn host_chunks_copy_the_bytes_of_any_range() {
    let ctx = GpuContext::new(&GpuContext::instance(), None).expect("a Vulkan adapter");
    let words: Vec<u32> = (0..1000u32).map(|i| i.wrapping_mul(2654435761)).collect();
    let bytes: &[u8] = bytemuck::cast_slice(&words);
    // 4000 bytes past a 1000-byte "binding": host chunks of 100 bytes
    let host = Staged::with_chunks(&ctx, "test", bytes, 1000, 100).expect("staged");
    assert!(host.on_host());
    assert_eq!(host.gpu_bytes(), 0);
    let gpu = Staged::with_chunks(&ctx, "test", bytes, 1 << 20, 100).expect("staged");
    assert!(!gpu.on_host());
    for (offset, size) in [
        (0, 4000),
        (0, 100),
        (96, 8),
        (100, 100),
        (1204, 1796),
        (3996, 4),
    ] {
        let want = &words[offset as usize / 4..(offset + size) as usize / 4];
        assert_eq!(
            copy_back(&ctx, &host, offset, size),
            want,
            "host {offset}+{size}"
        );
        assert_eq!(
            copy_back(&ctx, &gpu, offset, size),
            want,
            "gpu {offset}+{size}"
        );
    }
}
