// Message passing: each shader offers its parameters (as the body starts,
// and again at its end where the body assigns them); the manifest lists
// the messages a shader reads, and the names it asks attribute() for.
displacement bumpout(output varying float amount = 0; string tag = "bump";)
{
    amount = s;
}

surface readsall(float Kd = 0.5; output varying float result = 0;)
{
    float amount = 0;
    displacement("amount", amount);
    string tag = "";
    displacement("tag", tag);
    float d = 0;
    atmosphere("density", d);
    illuminance(P) {
        float ns = 0;
        lightsource("__nonspecular", ns);
        Ci += Cl * (1 - ns);
    }
    uniform string id = "";
    attribute("identifier:name", id);
    uniform float pair[2] = {0, 0};
    attribute("user:pair", pair);
    result = amount + d;
}
