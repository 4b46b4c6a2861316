//! Buckets: the image rendered in screen tiles in turn, each with sample
//! buffers of its own, so that the samples' memory is bounded by the
//! bucket, not the image (a 3840x2160 image at 8x8 samples holds 530 M
//! samples). Each bucket's buffers hold a *window* of samples: its pixels
//! widened by the pixel filter's reach (and a pixel more), so that every
//! sample a bucket pixel's filter reads is in its window; every stage runs
//! over the whole scene with the window as its screen (the bound stage
//! culls what lies outside it, the sample stage writes only inside it).
//! Sample positions and the stochastic-transparency hash use image-wide
//! sample coordinates, so an image rendered in any number of buckets is
//! the same, bit for bit (`tests/tests/buckets.rs`).

/// One bucket: its pixels and its window of samples.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Bucket {
    /// Its pixels: origin and size.
    pub tile_origin: [u32; 2],
    pub tile_size: [u32; 2],
    /// The samples its buffers hold: origin and size, in samples.
    pub window_origin: [u32; 2],
    pub window_size: [u32; 2],
}

/// Pixels beyond a tile that its window holds: the filter's half width,
/// rounded up, and one more (the composite's f32 footprint may round out).
pub fn reach(filter_width: [f32; 2]) -> [u32; 2] {
    filter_width.map(|w| (0.5 * w.max(0.0)).ceil().min(1e6) as u32 + 1)
}

/// The buckets of an image in tiles of `size` pixels, row by row.
pub fn plan(
    resolution: [u32; 2],
    pixel_samples: [u32; 2],
    filter_width: [f32; 2],
    size: [u32; 2],
) -> Vec<Bucket> {
    let [w, h] = resolution;
    let size = [size[0].clamp(1, w.max(1)), size[1].clamp(1, h.max(1))];
    let r = reach(filter_width);
    let mut out = Vec::new();
    for ty in (0..h).step_by(size[1] as usize) {
        for tx in (0..w).step_by(size[0] as usize) {
            let origin = [tx, ty];
            let tile = [size[0].min(w - tx), size[1].min(h - ty)];
            let lo: [u32; 2] = std::array::from_fn(|k| origin[k].saturating_sub(r[k]));
            let hi: [u32; 2] =
                std::array::from_fn(|k| (origin[k] + tile[k] + r[k]).min(resolution[k]));
            out.push(Bucket {
                tile_origin: origin,
                tile_size: tile,
                window_origin: std::array::from_fn(|k| lo[k] * pixel_samples[k]),
                window_size: std::array::from_fn(|k| (hi[k] - lo[k]) * pixel_samples[k]),
            });
        }
    }
    out
}

/// What a bucket's buffers cost, per sample and per pixel.
#[derive(Clone, Copy, Debug)]
pub struct BucketCosts {
    /// Bytes of each per-sample buffer (the largest binds alone).
    pub largest_per_sample: u64,
    pub total_per_sample: u64,
    /// Bytes per pixel (the image tile, its read-back, the depths).
    pub per_pixel: u64,
}

impl BucketCosts {
    fn bytes(&self, b: &Bucket) -> (u64, u64) {
        let samples = b.window_size[0] as u64 * b.window_size[1] as u64;
        let pixels = b.tile_size[0] as u64 * b.tile_size[1] as u64;
        // the largest buffer: a per-sample one or the image tile (16 bytes
        // a pixel), and all of them together
        (
            (samples * self.largest_per_sample).max(pixels * 16),
            samples * self.total_per_sample + pixels * self.per_pixel,
        )
    }
}

/// The bucket size for an image: the whole image when its buffers fit
/// `binding` (per buffer) and `budget` (all together), else the largest
/// tiles, halving the longer side, that do; `None` if not even a 16x16
/// tile fits.
pub fn bucket_size(
    resolution: [u32; 2],
    pixel_samples: [u32; 2],
    filter_width: [f32; 2],
    costs: BucketCosts,
    binding: u64,
    budget: Option<u64>,
) -> Option<[u32; 2]> {
    let mut size = resolution.map(|x| x.max(1));
    loop {
        let buckets = plan(resolution, pixel_samples, filter_width, size);
        let fits = buckets.iter().all(|b| {
            let (one, all) = costs.bytes(b);
            one <= binding && budget.is_none_or(|m| all <= m)
        });
        if fits {
            return Some(size);
        }
        if size[0] <= 16 && size[1] <= 16 {
            return None;
        }
        let k = usize::from(size[1] > size[0]);
        size[k] = size[k].div_ceil(2).max(16);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn buckets_tile_the_image_and_windows_hold_the_filter_reach() {
        let buckets = plan([100, 70], [2, 3], [2.0, 2.0], [32, 32]);
        assert_eq!(buckets.len(), 4 * 3);
        let mut covered = vec![0u32; 100 * 70];
        for b in &buckets {
            for y in 0..b.tile_size[1] {
                for x in 0..b.tile_size[0] {
                    covered[((b.tile_origin[1] + y) * 100 + b.tile_origin[0] + x) as usize] += 1;
                }
            }
            // two pixels of reach (half the width, rounded up, and one)
            for k in 0..2 {
                let ps = [2, 3][k];
                let lo = b.tile_origin[k].saturating_sub(2) * ps;
                let hi = (b.tile_origin[k] + b.tile_size[k] + 2).min([100, 70][k]) * ps;
                assert_eq!(b.window_origin[k], lo);
                assert_eq!(b.window_origin[k] + b.window_size[k], hi);
            }
        }
        assert!(covered.iter().all(|&c| c == 1));
        assert_eq!(buckets.last().unwrap().tile_size, [4, 6]);
    }

    #[test]
    fn the_whole_image_when_it_fits_else_tiles_that_do() {
        let costs = BucketCosts {
            largest_per_sample: 8,
            total_per_sample: 8,
            per_pixel: 40,
        };
        let fw = [2.0, 2.0];
        assert_eq!(
            bucket_size([640, 480], [4, 4], fw, costs, 128 << 20, None),
            Some([640, 480])
        );
        // 3840x2160 at 8x8 samples: 4.2 GB of samples in 128 MiB bindings
        let size = bucket_size([3840, 2160], [8, 8], fw, costs, 128 << 20, None).unwrap();
        for b in plan([3840, 2160], [8, 8], fw, size) {
            let (one, _) = costs.bytes(&b);
            assert!(one <= 128 << 20, "{b:?}");
        }
        // no smaller than needed: twice as wide or as tall does not fit
        let too_big = |s: [u32; 2]| {
            plan([3840, 2160], [8, 8], fw, s)
                .iter()
                .any(|b| costs.bytes(b).0 > 128 << 20)
        };
        assert!(
            too_big([size[0] * 2, size[1]]) || too_big([size[0], size[1] * 2]),
            "{size:?}"
        );
        // a budget smaller than the binding shrinks them further
        let small =
            bucket_size([3840, 2160], [8, 8], fw, costs, 128 << 20, Some(16 << 20)).unwrap();
        assert!(small[0] * small[1] < size[0] * size[1]);
        assert_eq!(
            bucket_size([64, 64], [64, 64], fw, costs, 1 << 10, None),
            None
        );
    }
}
