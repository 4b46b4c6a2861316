// Volume and imager shaders type-check but have no WGSL lowering.
volume fog(float density = 1;)
{
    Ci = Ci * density;
}

imager tint(color c = 1;)
{
    Ci = Ci * c;
}
