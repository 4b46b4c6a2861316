// surface shader 'constant'

fn sh_constant(ctx: ptr<function, ShadingContext>, params: u32) {
    (*ctx).Oi = (*ctx).Os;
    (*ctx).Ci = ((*ctx).Os * (*ctx).Cs);
}
