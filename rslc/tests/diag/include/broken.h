/* Included by error_in_include.sl: a function with a syntax error. */
float helper(float x)
{
    return x +;
}
