// Strings are hashes at run time: string functions fold only on constants.
surface names(string prefix = "wood";)
{
    string full = concat(prefix, ".tx");
    float isWood = match("^wood", prefix);
    string constant = format("%s-%d", "brick", 2);
    printf("%s %s %f\n", full, constant, isWood);
    Ci = isWood;
}
