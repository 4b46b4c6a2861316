// Texture access with channels and name/value arguments; string literals.
surface textures(string tex = "grid.tx", env = "sky.env", shad = "";
                 float blur = 0;)
{
    color c = color texture(tex);
    float red = float texture(tex[0], s, t);
    float g = texture(tex[1], s, t, "blur", blur, "width", 2);
    c += color texture(tex, s, t, s + 0.1, t, s, t + 0.1, s + 0.1, t + 0.1);
    c += color environment(env, reflect(I, N));
    c *= 1 - shadow(shad[0], P, "samples", 16, "bias", 0.01);
    string msg = "a \"quoted\" string\twith escapes\n";
    printf("%s %f\n", msg, red + g);
    Ci = c;
}

// texture() takes its type from what it is used with: a float beside a
// point or normal (a colour would not convert)
displacement gouged(float Km = 0.1; string map = "";)
{
    P += -Km * texture(map) * normalize(N);
    N = calculatenormal(P) * (1 + raylevel() + isshadowray());
}

// cast to a triple, a texture is its colour (components copied)
displacement castmap(string map = "";)
{
    P += vector texture(map) * 0.1;
}
