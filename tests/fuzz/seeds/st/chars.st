VAR_TEMP names : ARRAY [1..3] OF STRING := ['ab', 'c']; END_VAR
c := 'a'; wc := "é"; b := c < CHAR#'b' AND wc <> WCHAR#"$20AC";
c := STRING_TO_CHAR(names[1]); s := CONCAT(CHAR_TO_STRING(c), names[2]);
usi := CHAR_TO_USINT(c); c := BYTE_TO_CHAR(by); ws := WCHAR_TO_WSTRING(WSTRING_TO_WCHAR(ws));
