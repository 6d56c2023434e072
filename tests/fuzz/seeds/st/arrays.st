VAR_TEMP k : INT; END_VAR
FOR k := -2 TO 3 DO A[k] := A[k] + k * 2; END_FOR;
P.X := P.X + 1.5; P.N := A[0]; P.TAG := CONCAT(P.TAG, 'x'); P.V[I] := 7;
PS[I MOD 3] := P; PS[1].V[-2] := PS[0].N; I := PS[2].V[3] + A[-2];
A := P.V; P := PS[2];
