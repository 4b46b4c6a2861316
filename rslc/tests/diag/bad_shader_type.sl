surfac s() { Ci = 1; }
surface t() { Ci = 1; }
