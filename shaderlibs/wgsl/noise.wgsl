// rslc runtime library: noise.
//
// noise() and pnoise() are gradient (Perlin) noise in 1 to 4 dimensions:
// lattice points hashed with the PCG permutation, gradients with components
// +-1 (for 3 and 4 dimensions one component zeroed, as Perlin's improved
// noise; in 1 dimension eight magnitudes), quintic fade 6t^5 - 15t^4 + 10t^3.
// The result is mapped to [0, 1] with mean 0.5 (0.5 at lattice points).
// pnoise wraps the lattice with the integer part of each period (a period
// below 1 means "not periodic"). cellnoise is a hash of floor(p), uniform in
// [0, 1). Colour/point/vector results use three decorrelated seeds. Values do
// not match Pixar's noise; the character (frequency 1, range) does.
//
// Arguments are packed in a vec4: (x, 0, 0, 0), (x, y, 0, 0), (p, 0), (p, t),
// with `dims` the number of dimensions used.

fn rsl_lattice_hash(i: vec4<i32>, period: vec4<i32>, seed: u32) -> u32 {
    let wrapped = ((i % period) + period) % period;
    let c = bitcast<vec4<u32>>(select(i, wrapped, period > vec4<i32>(0)));
    var h = rsl_hash_u32(c.x ^ seed);
    h = rsl_hash_u32(h ^ c.y);
    h = rsl_hash_u32(h ^ c.z);
    return rsl_hash_u32(h ^ c.w);
}

fn rsl_gradient(h: u32, dims: u32) -> vec4<f32> {
    var g = vec4<f32>(
        select(-1.0, 1.0, (h & 1u) != 0u),
        select(-1.0, 1.0, (h & 2u) != 0u),
        select(-1.0, 1.0, (h & 4u) != 0u),
        select(-1.0, 1.0, (h & 8u) != 0u),
    );
    if dims == 1u {
        return vec4<f32>(g.x * f32(((h >> 4u) & 7u) + 1u) * 0.125, 0.0, 0.0, 0.0);
    }
    if dims == 2u {
        return vec4<f32>(g.xy, 0.0, 0.0);
    }
    if dims == 3u {
        let zero = (h >> 4u) % 3u;
        g.w = 0.0;
        g[zero] = 0.0;
        return g;
    }
    g[(h >> 4u) & 3u] = 0.0;
    return g;
}

// One lattice corner's contribution to gradient noise.
fn rsl_gnoise_corner(c: u32, i0: vec4<i32>, f0: vec4<f32>, w: vec4<f32>, per: vec4<i32>, dims: u32, seed: u32) -> f32 {
    let b = vec4<u32>(c & 1u, (c >> 1u) & 1u, (c >> 2u) & 1u, (c >> 3u) & 1u);
    let bf = vec4<f32>(b);
    let g = rsl_gradient(rsl_lattice_hash(i0 + vec4<i32>(b), per, seed), dims);
    let k = mix(vec4<f32>(1.0) - w, w, bf);
    return k.x * k.y * k.z * k.w * dot(g, f0 - bf);
}

// Signed gradient noise, roughly in [-1, 1].
fn rsl_gnoise(p: vec4<f32>, period: vec4<f32>, dims: u32, seed: u32) -> f32 {
    let fl = floor(p);
    let i0 = vec4<i32>(fl);
    let f0 = p - fl;
    let w = f0 * f0 * f0 * (f0 * (f0 * 6.0 - 15.0) + 10.0);
    let per = vec4<i32>(floor(period));
    // The 2^dims lattice corners, unrolled: no loop back-edges (lavapipe
    // and the megakernel's slice budget count those).
    var sum = rsl_gnoise_corner(0u, i0, f0, w, per, dims, seed);
    sum += rsl_gnoise_corner(1u, i0, f0, w, per, dims, seed);
    if dims >= 2u {
        sum += rsl_gnoise_corner(2u, i0, f0, w, per, dims, seed);
        sum += rsl_gnoise_corner(3u, i0, f0, w, per, dims, seed);
    }
    if dims >= 3u {
        sum += rsl_gnoise_corner(4u, i0, f0, w, per, dims, seed);
        sum += rsl_gnoise_corner(5u, i0, f0, w, per, dims, seed);
        sum += rsl_gnoise_corner(6u, i0, f0, w, per, dims, seed);
        sum += rsl_gnoise_corner(7u, i0, f0, w, per, dims, seed);
    }
    if dims >= 4u {
        for (var c = 8u; c < 16u; c += 4u) {
            sum += rsl_gnoise_corner(c, i0, f0, w, per, dims, seed);
            sum += rsl_gnoise_corner(c + 1u, i0, f0, w, per, dims, seed);
            sum += rsl_gnoise_corner(c + 2u, i0, f0, w, per, dims, seed);
            sum += rsl_gnoise_corner(c + 3u, i0, f0, w, per, dims, seed);
        }
    }
    let scale = array<f32, 5>(1.0, 2.0, 1.4, 1.1, 1.0);
    return sum * scale[min(dims, 4u)];
}

fn rsl_noise_f(p: vec4<f32>, period: vec4<f32>, dims: u32) -> f32 {
    return clamp(0.5 + 0.5 * rsl_gnoise(p, period, dims, 0u), 0.0, 1.0);
}

fn rsl_noise_v(p: vec4<f32>, period: vec4<f32>, dims: u32) -> vec3<f32> {
    return vec3<f32>(
        rsl_noise_f(p, period, dims),
        clamp(0.5 + 0.5 * rsl_gnoise(p, period, dims, 0x6b43a9b5u), 0.0, 1.0),
        clamp(0.5 + 0.5 * rsl_gnoise(p, period, dims, 0x2f1c3d27u), 0.0, 1.0),
    );
}

fn rsl_cell_hash(p: vec4<f32>, seed: u32) -> f32 {
    let h = rsl_lattice_hash(vec4<i32>(floor(p)), vec4<i32>(0), seed);
    return f32(h >> 8u) * (1.0 / 16777216.0);
}

fn rsl_cellnoise_f(p: vec4<f32>) -> f32 {
    return rsl_cell_hash(p, 0x85ebca6bu);
}

fn rsl_cellnoise_v(p: vec4<f32>) -> vec3<f32> {
    return vec3<f32>(rsl_cell_hash(p, 0x85ebca6bu), rsl_cell_hash(p, 0xc2b2ae35u), rsl_cell_hash(p, 0x27d4eb2fu));
}
