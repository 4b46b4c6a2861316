/* probe: one parameter of every kind, to check how the host fills
 * parameter blocks (the body only uses them). */
surface
probe(float Kd = .5;
      color tint = color (1, .5, .25);
      point center = point "shader" (0, 0, 0);
      point wcenter = point "world" (1, 0, 0);
      vector axis = vector "shader" (0, 0, 1);
      normal up = normal "shader" (0, 1, 0);
      matrix frame = matrix "shader" 1;
      string label = "world";
      float weights[3] = {1, 2, 3};
      point corners[2] = {(1, 0, 0), (0, 1, 0)};)
{
    float w = weights[0] + weights[1] + weights[2];
    point q = transform(frame, center) + axis + vector up + corners[1] - corners[0];
    if (label == "world")
        w += 1;
    Oi = Os;
    Ci = Os * Cs * tint * Kd * w * (1 + xcomp(q) + xcomp(wcenter));
}
