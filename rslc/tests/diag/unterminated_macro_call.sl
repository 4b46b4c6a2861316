#define F(x) x
surface s() { Ci = F(1; }
