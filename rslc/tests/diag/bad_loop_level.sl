surface s()
{
    while (1) {
        break 0;
        continue 2.5;
    }
}
