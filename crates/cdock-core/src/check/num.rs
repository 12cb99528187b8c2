//! [`Num`]: how every message prints a float.

use core::fmt::{self, Write};

/// A float in a message, with at most 6 significant digits: the value rounded to 6
/// significant digits with trailing zeros dropped, written as a plain decimal when its
/// decimal exponent (after rounding) is from -4 to 5, in scientific notation otherwise.
/// This is C's `printf("%.6g")` with Rust's exponent notation (`1e300`, not `1e+300`).
/// NaN, `inf`, `-inf`, `0` and `-0` are written as Rust writes them.
///
/// | value | text |
/// |---|---|
/// | `0.5`, `72000.0`, `1.5e-3` | `0.5`, `72000`, `0.0015` |
/// | `1e300`, `1e-7`, `42164e3` | `1e300`, `1e-7`, `4.2164e7` |
/// | `1.2345678e300`, `0.1 + 0.2`, `123456.7` | `1.23457e300`, `0.3`, `123457` |
/// | `999999.7`, `-2.5e-5` | `1e6`, `-2.5e-5` |
///
/// Error messages use it for every float they print (`chaser mass m = 1.23457e300 kg
/// ...`), so a value never prints as hundreds of digits; formatter width and alignment
/// apply to the whole text.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Num(pub f64);

/// Significant digits of [`Num`].
const DIGITS: usize = 6;

impl fmt::Display for Num {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let x = self.0;
        if !x.is_finite() || x == 0.0 {
            return fmt::Display::fmt(&x, f);
        }
        // `-d.ddddde-7`: rounded to 6 significant digits (a carry moves the exponent).
        let mut sci = Buf::new();
        write!(sci, "{:.*e}", DIGITS - 1, x.abs())?;
        let (mantissa, exp) = sci.as_str().split_once('e').ok_or(fmt::Error)?;
        let exp: i32 = exp.parse().map_err(|_| fmt::Error)?;
        let mut digits = Buf::new();
        for c in mantissa.chars().filter(char::is_ascii_digit) {
            digits.write_char(c)?;
        }
        // The first digit of a non-zero value is not 0, so at least one digit stays.
        let digits = digits.as_str().trim_end_matches('0');
        let mut out = Buf::new();
        if x < 0.0 {
            out.write_char('-')?;
        }
        if (-4..6).contains(&exp) {
            plain(&mut out, digits, exp)?;
        } else {
            let (first, rest) = digits.split_at_checked(1).ok_or(fmt::Error)?;
            out.write_str(first)?;
            if !rest.is_empty() {
                write!(out, ".{rest}")?;
            }
            write!(out, "e{exp}")?;
        }
        f.pad(out.as_str())
    }
}

/// `digits` (`d1 d2 ...`, the value `d1.d2... x 10^exp`) as a plain decimal, `exp` from
/// -4 to 5.
fn plain(out: &mut Buf, digits: &str, exp: i32) -> fmt::Result {
    match usize::try_from(exp) {
        Ok(e) => {
            let int = e + 1;
            let (head, tail) = digits
                .split_at_checked(int.min(digits.len()))
                .ok_or(fmt::Error)?;
            out.write_str(head)?;
            for _ in digits.len()..int {
                out.write_char('0')?;
            }
            if !tail.is_empty() {
                write!(out, ".{tail}")?;
            }
        }
        Err(_) => {
            out.write_str("0.")?;
            for _ in 1..exp.unsigned_abs() {
                out.write_char('0')?;
            }
            out.write_str(digits)?;
        }
    }
    Ok(())
}

/// A text on the stack: the longest [`Num`] writes is `-1.23457e-308` (13 bytes) or
/// `-0.000123457` (12 bytes).
struct Buf {
    bytes: [u8; 32],
    len: usize,
}

impl Buf {
    const fn new() -> Self {
        Self {
            bytes: [0; 32],
            len: 0,
        }
    }

    fn as_str(&self) -> &str {
        self.bytes
            .get(..self.len)
            .and_then(|b| core::str::from_utf8(b).ok())
            .unwrap_or("")
    }
}

impl Write for Buf {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        let end = self.len + s.len();
        let slot = self.bytes.get_mut(self.len..end).ok_or(fmt::Error)?;
        slot.copy_from_slice(s.as_bytes());
        self.len = end;
        Ok(())
    }
}

#[cfg(all(test, feature = "alloc"))]
mod tests {
    use super::Num;
    use alloc::format;

    fn text(x: f64) -> alloc::string::String {
        format!("{}", Num(x))
    }

    #[test]
    fn short_values_print_as_written() {
        for (x, t) in [
            (0.5, "0.5"),
            (72000.0, "72000"),
            (1.5e-3, "0.0015"),
            (1e-4, "0.0001"),
            (123_456.0, "123456"),
            (-20e3, "-20000"),
            (1.0, "1"),
            (100.0, "100"),
            (0.05, "0.05"),
        ] {
            assert_eq!(text(x), t, "{x:e}");
        }
    }

    #[test]
    fn large_and_small_exponents_are_scientific() {
        for (x, t) in [
            (1e300, "1e300"),
            (-1e300, "-1e300"),
            (1e-7, "1e-7"),
            (9.9e-5, "9.9e-5"),
            (42164e3, "4.2164e7"),
            (1e6, "1e6"),
            (f64::MAX, "1.79769e308"),
            (f64::MIN_POSITIVE, "2.22507e-308"),
            (5e-324, "4.94066e-324"),
        ] {
            assert_eq!(text(x), t, "{x:e}");
        }
    }

    #[test]
    fn more_digits_are_rounded_to_six() {
        for (x, t) in [
            (1.234_567_8e300, "1.23457e300"),
            (0.1 + 0.2, "0.3"),
            (123_456.7, "123457"),
            (999_999.7, "1e6"),
            (0.000_123_456_78, "0.000123457"),
            (core::f64::consts::PI, "3.14159"),
            (-2.718_281_828e-9, "-2.71828e-9"),
        ] {
            assert_eq!(text(x), t, "{x:e}");
        }
        // Never more than 6 significant digits, whatever the value.
        let mut x = 1.234_567_890_123e-320_f64;
        while x.is_finite() {
            let s = text(x);
            let mantissa = s.split('e').next().unwrap_or("");
            let sig = mantissa
                .trim_start_matches(['-', '0', '.'])
                .chars()
                .filter(char::is_ascii_digit)
                .count();
            assert!(sig <= 6 && s.len() <= 13, "{x:e} -> {s}");
            x *= 7.3;
        }
    }

    #[test]
    fn special_values_and_padding() {
        assert_eq!(text(f64::NAN), "NaN");
        assert_eq!(text(f64::INFINITY), "inf");
        assert_eq!(text(f64::NEG_INFINITY), "-inf");
        assert_eq!(text(0.0), "0");
        assert_eq!(text(-0.0), "-0");
        assert_eq!(format!("[{:>8}]", Num(0.5)), "[     0.5]");
    }
}
