surface s()
{
    break;
    for (;;) {
        while (1) {
            break 2;
            continue 3;
        }
    }
}
