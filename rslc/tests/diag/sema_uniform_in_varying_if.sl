surface s()
{
    uniform float count = 0;
    float inferred = 0;
    if (s > 0.5) {
        count = 1;
        inferred = 1;
    }
    uniform float later = inferred;
    Ci = count * later;
}
