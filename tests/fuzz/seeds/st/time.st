t := T#1h2m3s4ms * 2 + TIME#-1.5s / 3;
td := TOD#12:30:15.25 + T#1s; dt := DT#2024-01-31-12:30:15.25 - T#1d;
t := dt - DT#2024-01-01-00:00:00; b := DA < D#2024-02-01;
w.3 := TRUE; w.%B1 := 16#AB; b := lw.%X63 XOR dw.%W1.0;
lw := ROL(lw, 3) AND SHL(LWORD#16#FF, 4);
