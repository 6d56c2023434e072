VAR_TEMP w : ARRAY [-1..2] OF DINT := [4, -3]; m : ARRAY [0..1, 1..3] OF LREAL; k, j : INT; END_VAR
FOR k := 0 TO 1 DO FOR j := 1 TO 3 DO m[k, j] := m[k][j] + k * 0.5 - j; END_FOR; END_FOR;
w[I MOD 4 - 1] := w[-1] * w[0]; I := w[2] + TIME_IN_MS_TO_DINT(T#1.5s);
