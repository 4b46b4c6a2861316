/* Control flow: loops, conditionals, break/continue with levels. */
surface statements(float n = 4;)
{
    float i, j, sum = 0;
    for (i = 0; i < n; i += 1) {
        for (j = 0; j < n; j += 1) {
            if (j > i)
                continue 2;
            else if (j == i) {
                break;
            } else
                sum += i * j;
            if (sum > 100) break 2;
        }
    }
    while (sum > 1)
        sum /= 2;
    for (;;) { break; }
    {
        float inner = sum;
        ;
        Ci = inner;
    }
    if (sum < 0) {
    }
    Oi = 1;
}

// random() stored in a uniform variable: one number per grid (COMPAT.md)
surface gridcolour()
{
    uniform color c = color(random(), random(), random());
    uniform float k;
    k = random();
    Ci = c * k * random();
}
