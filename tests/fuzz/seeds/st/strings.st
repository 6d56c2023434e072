s := CONCAT('ab$'c', INT_TO_STRING(i), MID(s, 2, 1));
i := LEN(s) + FIND(s, 'c');
s := REPLACE(INSERT(s, 'zz', 1), 'q', 2, 3);
ws := "$00E9t";
b := GT(i, 2, 1) AND s <> LEFT(s, 1) OR EQ(RIGHT(s, 2), DELETE(s, 1, 1));
