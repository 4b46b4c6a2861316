// surface shader 'comments'

fn sh_comments(ctx: ptr<function, ShadingContext>, params: u32) {
    var l_x: f32 = (1.0 + 2.0);
    l_x = (l_x + 1.0);
    (*ctx).Ci = vec3<f32>(l_x);
}
