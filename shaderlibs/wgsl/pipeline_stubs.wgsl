// Stand-ins for what the pipeline provides, used only by rslc to validate
// generated code (see rslc/ABI.md, "What the pipeline provides"). The
// pipeline declares rsl_params at a binding of its choice and generates the
// real functions (rsl_light_eval dispatches to light shaders by id).

@group(0) @binding(0) var<storage, read> rsl_params: array<u32>;

fn rsl_primvar(word: u32, value: f32) -> f32 {
    return value;
}

fn rsl_primvar3(word: u32, value: vec3<f32>) -> vec3<f32> {
    return value;
}

fn rsl_light_count(ctx: ptr<function, ShadingContext>) -> u32 {
    return 0u;
}

fn rsl_light_eval(ctx: ptr<function, ShadingContext>, k: u32, ps: vec3<f32>) -> RslLightSample {
    return RslLightSample(vec3<f32>(0.0), vec3<f32>(0.0), vec3<f32>(0.0), RSL_LIGHT_NONE);
}

fn rsl_light_matches(ctx: ptr<function, ShadingContext>, k: u32, category: u32) -> bool {
    return true;
}

fn rsl_space_matrix(ctx: ptr<function, ShadingContext>, space: u32) -> mat4x4<f32> {
    return rsl_mat_scalar(1.0);
}

fn rsl_texture(ctx: ptr<function, ShadingContext>, name: u32, channel: u32, st: RslQuad, opts: RslTexOpts) -> vec4<f32> {
    return vec4<f32>(opts.fill);
}

fn rsl_environment(ctx: ptr<function, ShadingContext>, name: u32, channel: u32, dirs: RslDirQuad, opts: RslTexOpts) -> vec4<f32> {
    return vec4<f32>(opts.fill);
}

fn rsl_shadow(ctx: ptr<function, ShadingContext>, name: u32, channel: u32, points: RslDirQuad, opts: RslTexOpts) -> f32 {
    return 0.0;
}

fn rsl_lookup(ctx: ptr<function, ShadingContext>, what: u32, k: u32, name: u32, name2: u32, out: ptr<function, array<f32, 16>>) -> f32 {
    return 0.0;
}

// Message passing: a shader's parameter value, offered to the lookups of
// `kind` (RSL_LOOKUP_SURFACE for a surface shader's, ...) that ask for
// `name`; the pipeline keeps those some shader of the scene asks for.
fn rsl_message_out(ctx: ptr<function, ShadingContext>, kind: u32, name: u32, ty: u32, value: vec3<f32>) {
}

// The loop guard (rsl_glue.wgsl): whether the invocation has run as many
// loop iterations as the device allows, and the report of a loop cut.
fn rsl_loop_over(ctx: ptr<function, ShadingContext>) -> bool {
    return (*ctx).iterations >= 16777216u;
}

fn rsl_loop_cut(ctx: ptr<function, ShadingContext>, which: u32) {
}
