//! How the tutor writes a number, on every screen and in every message.

/// A number as the tutor shows it: up to 4 significant decimals, no float noise.
pub fn format_number(x: f64) -> String {
    if x == 0.0 {
        return "0".to_string();
    }
    if x.abs() < 1e-3 || x.abs() >= 1e6 {
        let s = format!("{x:.2e}");
        return s.replace(".00e", "e");
    }
    let digits = (4 - x.abs().log10().floor() as i32 - 1).clamp(0, 6) as usize;
    let s = format!("{x:.digits$}");
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

/// A count with its noun: "1 episode", "2 episodes" (the noun's plural is `noun` + "s").
pub fn count(n: impl Into<u64>, noun: &str) -> String {
    let n = n.into();
    if n == 1 {
        format!("1 {noun}")
    } else {
        format!("{n} {noun}s")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn formats_numbers_without_float_noise() {
        assert_eq!(format_number(0.30000000000000004), "0.3");
        assert_eq!(format_number(0.99), "0.99");
        assert_eq!(format_number(1e-10), "1e-10");
        assert_eq!(format_number(-12.5), "-12.5");
        assert_eq!(format_number(1234.5678), "1235");
    }

    #[test]
    fn counts_say_one_without_an_s() {
        assert_eq!(count(1u64, "episode"), "1 episode");
        assert_eq!(count(0u64, "sweep"), "0 sweeps");
        assert_eq!(count(1_745_376u64, "sweep"), "1745376 sweeps");
    }
}
