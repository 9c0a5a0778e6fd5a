//! LMGC90's fixed-column text fields. Its readers (`mod_RBDY3`, `mod_a_BDARY_POLYR`,
//! `mod_tact_behaviour`, `mod_bulk_behaviour`, …) read DATBOX lines with Fortran edit
//! descriptors at fixed columns: a key such as `coo1=` and its value sit at the same columns in
//! every file, a value is 14 characters wide in the `1PE14.7` style (`-1.0000000E-02`, `E`, `e`
//! or `D` for the exponent, always signed and of two digits), a count or index is an `I7`
//! right-aligned after its key. The layouts were taken from a DATBOX written by LMGC90's own
//! pre-processor (tests/data/lmgc90-datbox).

/// The exponent letter of a number: `E` in BODIES.DAT (Fortran), `e` where pylmgc90 writes
/// (bulk and contact laws, DOF.INI values, DRV_DOF.DAT), `D` for the time stamps.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Exp {
    Upper,
    Lower,
    Double,
}

/// `x` as a 14-character `1PE14.7` field: a sign or a space, one digit, seven decimals, the
/// exponent letter, its sign and two digits. Magnitudes below 1e-99 are written as 0 (the
/// field has no room for three exponent digits; no coordinate, mass or force of a deck is
/// that small unless it is rounding noise).
pub fn real(x: f64, e: Exp) -> String {
    let letter = match e {
        Exp::Upper => 'E',
        Exp::Lower => 'e',
        Exp::Double => 'D',
    };
    let x = if x.abs() < 1e-99 { 0.0 } else { x };
    let s = format!("{:.7e}", x.abs());
    let (mantissa, exponent) = s.split_once('e').unwrap_or((&s, "0"));
    let exponent: i32 = exponent.parse().unwrap_or(0);
    let sign = if x < 0.0 { '-' } else { ' ' };
    let esign = if exponent < 0 { '-' } else { '+' };
    format!("{sign}{mantissa}{letter}{esign}{:02}", exponent.abs())
}

/// A real value read from a field (Fortran exponents `D` and `d` accepted).
pub fn parse_real(field: &str) -> Option<f64> {
    let t = field.trim().replace(['D', 'd'], "e");
    t.parse::<f64>().ok().filter(|x| x.is_finite())
}

/// The characters `from..to` (0-based, end excluded) of a line, or `None` past its end.
pub fn columns(line: &str, from: usize, to: usize) -> Option<&str> {
    line.get(from..to.min(line.len())).filter(|s| !s.is_empty())
}

/// The real value keyed `key` (5 characters, `coo1=`) at column `at` of a line, as LMGC90
/// reads it: the key must stand exactly there and the value fills the next 14 columns.
pub fn keyed_real(line: &str, key: &str, at: usize) -> Option<f64> {
    if line.get(at..at + key.len())? != key {
        return None;
    }
    let from = at + key.len();
    parse_real(columns(line, from, from + 14)?)
}

/// The integer keyed `key` at column `at`, in the `width` columns after the key.
pub fn keyed_int(line: &str, key: &str, at: usize, width: usize) -> Option<i64> {
    if line.get(at..at + key.len())? != key {
        return None;
    }
    let from = at + key.len();
    columns(line, from, from + width)?.trim().parse().ok()
}

/// The columns of the three `key=` fields of a value line (`coo1=`, `coo2=`, `coo3=`; `I1  =`;
/// `X(1)=`; `a(1)=`; `axe1=`; `ver1=`): 29, 50 and 71, values from 34, 55 and 76.
pub const TRIPLE: [usize; 3] = [29, 50, 71];

/// A line of three keyed reals after 29 columns of `lead` (a keyword line's start, or
/// spaces), with `tail` after the last value (two spaces on node lines).
pub fn triple_line(lead: &str, keys: [&str; 3], v: [f64; 3], e: Exp, tail: &str) -> String {
    format!(
        "{lead:<29}{}{}  {}{}  {}{}{tail}",
        keys[0],
        real(v[0], e),
        keys[1],
        real(v[1], e),
        keys[2],
        real(v[2], e)
    )
}

/// The three reals keyed `keys` at [`TRIPLE`]'s columns.
pub fn read_triple(line: &str, keys: [&str; 3]) -> Option<[f64; 3]> {
    Some([
        keyed_real(line, keys[0], TRIPLE[0])?,
        keyed_real(line, keys[1], TRIPLE[1])?,
        keyed_real(line, keys[2], TRIPLE[2])?,
    ])
}

/// A 5-character name field (a body, contactor, colour, law nickname), padded or checked.
pub fn name5(s: &str) -> String {
    format!("{s:<5.5}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reals_are_written_as_fortran_1pe14_7() {
        assert_eq!(real(0.012407010, Exp::Upper), " 1.2407010E-02");
        assert_eq!(real(-500.0, Exp::Lower), "-5.0000000e+02");
        assert_eq!(real(0.0, Exp::Double), " 0.0000000D+00");
        assert_eq!(real(-1.3877788e-17, Exp::Upper), "-1.3877788E-17");
        assert_eq!(real(9.99999999e5, Exp::Upper), " 1.0000000E+06");
        assert_eq!(real(1e-120, Exp::Upper), " 0.0000000E+00");
        for x in [1.0, -2.5e-7, 3.14159265e20, 6.02e23] {
            assert_eq!(real(x, Exp::Upper).len(), 14);
            let back = parse_real(&real(x, Exp::Double)).unwrap();
            assert!((back - x).abs() <= 1e-7 * x.abs());
        }
    }

    #[test]
    fn keyed_fields_are_read_at_their_columns_only() {
        let l = triple_line(
            " NO6xx      1",
            ["coo1=", "coo2=", "coo3="],
            [0.03, -0.5, 1e3],
            Exp::Upper,
            "  ",
        );
        assert_eq!(l.len(), 92);
        assert_eq!(
            read_triple(&l, ["coo1=", "coo2=", "coo3="]),
            Some([0.03, -0.5, 1e3])
        );
        // One column off: not read.
        assert_eq!(
            read_triple(&format!(" {l}"), ["coo1=", "coo2=", "coo3="]),
            None
        );
        assert_eq!(keyed_int("  x  nb=      7", "nb=", 5, 7), Some(7));
        assert_eq!(keyed_int("  x  nb=    abc", "nb=", 5, 7), None);
    }
}
