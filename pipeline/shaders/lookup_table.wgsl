// Lookup tables in rsl_params (upload_shading.rs lookup_table): the
// frame's option()/rendererinfo() table and each attribute set's
// attribute() table. Shared by the stage modules' RSL glue and the imager
// pass.

// The entry `key`, `name` of the table at word `at` (upload_shading.rs
// lookup_table): 1 and its words in `out`, else 0.
fn rsl_lookup_table(ctx: ptr<function, ShadingContext>, at0: u32, key: u32, name: u32, out: ptr<function, array<f32, 16>>) -> f32 {
    var at = at0;
    let n = rsl_params[at];
    at += 1u;
    for (var e = 0u; e < n; e++) {
        (*ctx).iterations += 1u;
        let count = min(rsl_params[at + 2u], 16u);
        if rsl_params[at] == key && rsl_params[at + 1u] == name {
            for (var i = 0u; i < count; i++) {
                (*out)[i] = bitcast<f32>(rsl_params[at + 3u + i]);
            }
            return 1.0;
        }
        at += 3u + rsl_params[at + 2u];
    }
    return 0.0;
}
