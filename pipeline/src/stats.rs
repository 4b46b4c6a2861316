//! What one frame did, read back from the GPU's counters.

use std::fmt;

/// Micropolygon raster-bounding-box sizes, counted in pixel centres inside
/// the box (the thesis's Table 7.6 buckets).
pub const HISTOGRAM_BUCKETS: [&str; 4] = ["0", "1", "2-3", "4+"];

#[derive(Clone, Debug, Default, PartialEq)]
pub struct RenderStats {
    /// What the renderer changed to fit the device (textures made
    /// smaller), first among the warnings.
    pub notes: Vec<String>,
    pub input_patches: u64,
    /// Of the input patches, those made from subdivision meshes: regular
    /// faces as exact Bezier patches, and table patches.
    pub subdivision_patches: [u64; 2],
    /// Distinct subdivision ring configurations (tables) of the scene.
    pub subdivision_configs: u64,
    /// Table-patch Catmull-Clark splits, their children that became
    /// Bezier patches, and grids diced from tables.
    pub table_splits: u64,
    pub table_to_bezier: u64,
    pub table_grids: u64,
    /// Patch records and ring points the splits allocated.
    pub pool_records: u64,
    pub pool_points: u64,
    /// Bound-stage visits (each input patch and each split child once).
    pub bounds: u64,
    pub splits: u64,
    pub culled: u64,
    /// Patches dropped after `eye_splits` splits across the eye plane.
    pub eye_split_drops: u64,
    /// Grids diced, by the queue that held them: over 64 points (up to
    /// 16x16), 17 to 64 (up to 8x8), at most 16 (up to 4x4).
    pub grids: [u64; 3],
    /// Micropolygons rasterized (those with a non-finite corner are not).
    pub micropolygons: u64,
    /// Micropolygons of the diced grids: (nu - 1)(nv - 1) each.
    pub diced_micropolygons: u64,
    /// Micropolygons whose raster box was clamped to the sampler's limit.
    pub clamped_micropolygons: u64,
    pub histogram: [u64; 4],
    /// Megakernel slices (dispatches) or multipass levels run.
    pub slices: u64,
    /// Buckets the image was rendered in (`gpu::buckets`), and batches
    /// its patch records were (`gpu::batches`).
    pub buckets: u64,
    pub batches: u64,
    /// The most scene ring points one batch copied to the point pool (all
    /// of them in one batch).
    pub batch_ring_points: u64,
    /// Paged textures (`gpu::texture_pages`): the pages loaded this frame,
    /// and the bucket runs repeated to use them.
    pub texture_pages_loaded: u64,
    pub texture_reruns: u64,
    /// Per queue (split, dice16, dice8, dice4): items pushed, and capacity.
    pub queue_items: [u64; 4],
    pub queue_capacity: [u64; 4],
    /// Frames re-run because a queue overflowed.
    pub overflow_reruns: u32,
    /// GPU time of the final run in milliseconds (timestamp queries where the
    /// adapter has them, else wall time around submit and wait).
    pub gpu_ms: f64,
    pub gpu_time_source: &'static str,
    /// Of `gpu_ms`, the composite pass.
    pub gpu_composite_ms: f64,
    /// Wall time from the first submission to the image read back, and its
    /// two parts: the stages (with the per-submission control read-backs)
    /// and composite with the image read-back.
    pub wall_ms: f64,
    pub stage_wall_ms: f64,
    pub composite_wall_ms: f64,
    /// "megakernel" or "multipass".
    pub exec: &'static str,
    /// How `Exec::Auto` chose `exec` where it measured
    /// ([`crate::gpu::exec_choice`]): "measured: megakernel 2.1 ms,
    /// multipass 3.0 ms: megakernel", or "recorded: ..."; empty otherwise.
    /// A measured frame's `pipeline_build_ms` counts both executors'.
    pub exec_choice: String,
    /// Megakernel workgroup steps that did work, and that found none.
    pub steps: u64,
    pub idle_steps: u64,
    pub adapter: String,
    /// Whether z-test and colour used 64-bit atomics or the fallback.
    pub depth_path: &'static str,
    /// "link", "inline" or "builtin": how surfaces were shaded.
    pub shading: &'static str,
    /// Time spent building shader modules and pipelines for this frame (0
    /// when the pipelines were already built).
    pub pipeline_build_ms: f64,
    /// Grid points a displacement shader moved farther than the
    /// `displacementbound` (geometry there may be culled wrongly).
    pub displacement_over_bound: u64,
    /// Constructive solid geometry: fragments of solids' surfaces the
    /// samples kept, samples that resolved them, samples with more than
    /// the resolve keeps (their farthest were ignored), and re-runs of the
    /// frame with a larger fragment pool.
    pub solid_fragments: u64,
    pub solid_samples: u64,
    pub solid_crowded_samples: u64,
    pub solid_reruns: u32,
}

impl RenderStats {
    /// What the user should know about this frame: geometry that was
    /// dropped or approximated, and frames that had to be re-run.
    pub fn warnings(&self) -> Vec<String> {
        let mut w = self.notes.clone();
        if self.eye_split_drops > 0 {
            w.push(format!(
                "{} patch pieces crossing the eye plane were dropped after the eye-split limit",
                self.eye_split_drops
            ));
        }
        if self.clamped_micropolygons > 0 {
            w.push(format!(
                "{} micropolygons were larger than the sampler's limit and were clipped",
                self.clamped_micropolygons
            ));
        }
        if self.displacement_over_bound > 0 {
            w.push(format!(
                "{} displaced points moved farther than their displacementbound (raise Attribute \"displacementbound\" \"sphere\")",
                self.displacement_over_bound
            ));
        }
        if self.solid_crowded_samples > 0 {
            w.push(format!(
                "{} samples met more solid surfaces than the resolve keeps (16); the farthest were ignored",
                self.solid_crowded_samples
            ));
        }
        if self.overflow_reruns > 0 {
            w.push(format!(
                "work queues overflowed; the frame was re-run {} times with larger queues ({} items each)",
                self.overflow_reruns, self.queue_capacity[0]
            ));
        }
        w
    }
}

impl fmt::Display for RenderStats {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "adapter              {}", self.adapter)?;
        writeln!(f, "input patches        {}", self.input_patches)?;
        writeln!(
            f,
            "  from subdivision   {} regular faces as Bezier, {} table patches ({} configurations)",
            self.subdivision_patches[0], self.subdivision_patches[1], self.subdivision_configs
        )?;
        writeln!(
            f,
            "table patches        {} splits, {} children to Bezier, {} grids, pools {} records {} points",
            self.table_splits, self.table_to_bezier, self.table_grids, self.pool_records, self.pool_points
        )?;
        writeln!(f, "bounds               {}", self.bounds)?;
        writeln!(f, "splits               {}", self.splits)?;
        writeln!(f, "culled               {}", self.culled)?;
        writeln!(f, "eye-split drops      {}", self.eye_split_drops)?;
        writeln!(
            f,
            "grids 16/8/4         {} / {} / {}",
            self.grids[0], self.grids[1], self.grids[2]
        )?;
        writeln!(f, "micropolygons        {}", self.micropolygons)?;
        let total = self.histogram.iter().sum::<u64>().max(1) as f64;
        write!(f, "pixels in mp bbox   ")?;
        for (name, n) in HISTOGRAM_BUCKETS.iter().zip(self.histogram) {
            write!(f, " {name}: {:.1}%", 100.0 * n as f64 / total)?;
        }
        writeln!(f)?;
        writeln!(f, "clamped micropolys   {}", self.clamped_micropolygons)?;
        writeln!(f, "execution            {}", self.exec)?;
        if !self.exec_choice.is_empty() {
            writeln!(f, "execution chosen     {}", self.exec_choice)?;
        }
        writeln!(f, "shading              {}", self.shading)?;
        writeln!(f, "pipeline build       {:.1} ms", self.pipeline_build_ms)?;
        writeln!(f, "over displacement bd {}", self.displacement_over_bound)?;
        writeln!(f, "slices               {}", self.slices)?;
        writeln!(f, "buckets              {}", self.buckets)?;
        writeln!(f, "batches              {}", self.batches)?;
        if self.texture_pages_loaded > 0 || self.texture_reruns > 0 {
            writeln!(
                f,
                "texture pages        {} loaded, {} bucket re-runs",
                self.texture_pages_loaded, self.texture_reruns
            )?;
        }
        writeln!(
            f,
            "steps (idle)         {} ({})",
            self.steps, self.idle_steps
        )?;
        let names = ["split", "dice16", "dice8", "dice4"];
        for (i, name) in names.iter().enumerate() {
            writeln!(
                f,
                "queue {name:<14} {} of {}",
                self.queue_items[i], self.queue_capacity[i]
            )?;
        }
        writeln!(f, "overflow re-runs     {}", self.overflow_reruns)?;
        if self.solid_fragments > 0 {
            writeln!(
                f,
                "solids               {} fragments, {} samples resolved, {} crowded, {} pool re-runs",
                self.solid_fragments,
                self.solid_samples,
                self.solid_crowded_samples,
                self.solid_reruns
            )?;
        }
        writeln!(f, "depth path           {}", self.depth_path)?;
        writeln!(
            f,
            "gpu time             {:.3} ms ({})",
            self.gpu_ms, self.gpu_time_source
        )?;
        writeln!(f, "  of which composite {:.3} ms", self.gpu_composite_ms)?;
        write!(
            f,
            "wall time            {:.3} ms (stages {:.3}, composite and read-back {:.3})",
            self.wall_ms, self.stage_wall_ms, self.composite_wall_ms
        )
    }
}
