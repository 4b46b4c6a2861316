/*
 * Both comment styles, comments inside expressions and a line
 * continuation in a macro.
 */
// a line comment
surface /* between tokens */ comments(/* empty */)
{
    float x = 1 /* inline */ + // trailing
        2;
#define LONG_MACRO(a) \
    ((a) + \
     1)
    x = LONG_MACRO(x); // done
    Ci = x; /* unterminated-looking // but fine */
}
