/* attrs: what attribute() finds, as colour (attributes test).
 * red: "identifier:name" is "strip", "ShadingRate" 0.01, "Sides" 1;
 * green: "user:weight" is 0.25, "user:tint" (0.1, 0.2, 0.3), the float
 *        array "user:pair" (1, 2), and the point "user:where", in
 *        current space, is (1, 2, 3) in object space;
 * blue: a name never given fails, and so does "user:weight" read into a
 *       colour (the wrong type). */
surface
attrs()
{
    uniform string id = "";
    uniform float sr = 0, sides = 0;
    float red = (attribute("identifier:name", id) == 1 && id == "strip"
                 && attribute("ShadingRate", sr) == 1 && sr == 0.01
                 && attribute("Sides", sides) == 1 && sides == 1) ? 1 : 0;
    uniform float w = 0;
    uniform color tint = 0;
    uniform float pair[2] = {0, 0};
    uniform point where = 0;
    float okp = attribute("user:where", where);
    point wo = transform("object", where);
    float green = (attribute("user:weight", w) == 1 && w == 0.25
                   && attribute("user:tint", tint) == 1 && tint == color(0.1, 0.2, 0.3)
                   && attribute("user:pair", pair) == 1 && pair[0] == 1 && pair[1] == 2
                   && okp == 1 && distance(wo, point(1, 2, 3)) < 1e-4) ? 1 : 0;
    uniform float none = 0;
    uniform color wrong = 0;
    float blue = (attribute("user:none", none) == 0
                  && attribute("user:weight", wrong) == 0) ? 1 : 0;
    Ci = color(red, green, blue);
    Oi = 1;
}
