ALGORITHM REQ
VAR_TEMP k : INT := 3; n : STRING := 'x'; END_VAR
FOR i := 0 TO 10 BY 2 DO
  IF i > k THEN EXIT; END_IF;
  di := di + i * 2 MOD 3;
END_FOR;
WHILE usi < 250 DO usi := usi + 7; END_WHILE;
REPEAT ui := ui - 1; UNTIL ui < 100 END_REPEAT;
CASE di OF 1, 3: lr := SQRT(2.0); 4..6: r := REAL#1.5; ELSE b := NOT b; END_CASE;
END_ALGORITHM
