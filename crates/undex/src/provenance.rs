//! Where a result comes from: the undex version, the git commit it was built from (and
//! whether that checkout had uncommitted changes), the compiler, the date of the run and
//! the SHA-256 of the case as run. Written into summary.json and the report; not part of
//! any comparison between runs.

use crate::summary::Provenance;
use sha2::{Digest, Sha256};

/// SHA-256 of a text, in hex.
pub fn sha256(text: &str) -> String {
    Sha256::digest(text.as_bytes()).iter().map(|b| format!("{b:02x}")).collect()
}

/// The provenance of a run of `case_text` (the case as run, after --set).
pub fn describe(case_text: Option<&str>) -> Provenance {
    let git_dirty = match env!("UNDEX_GIT_DIRTY") {
        "true" => Some(true),
        "false" => Some(false),
        _ => None,
    };
    Provenance {
        undex_version: env!("CARGO_PKG_VERSION").to_string(),
        git_commit: env!("UNDEX_GIT_COMMIT").to_string(),
        git_dirty,
        rustc: env!("UNDEX_RUSTC").to_string(),
        date_utc: utc_now(),
        case_sha256: case_text.map(sha256),
    }
}

/// The current time as ISO 8601 UTC, to the second.
pub fn utc_now() -> String {
    let s = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map(|d| d.as_secs()).unwrap_or(0);
    let (days, rem) = ((s / 86_400) as i64, s % 86_400);
    let (y, m, d) = civil_from_days(days);
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}

/// (year, month, day) of a day count since 1970-01-01 (H. Hinnant's civil_from_days).
fn civil_from_days(z: i64) -> (i64, u32, u32) {
    let z = z + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z.rem_euclid(146_097);
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = (doy - (153 * mp + 2) / 5 + 1) as u32;
    let m = if mp < 10 { mp + 3 } else { mp - 9 } as u32;
    (yoe + era * 400 + i64::from(m <= 2), m, d)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// References: known dates, and the SHA-256 test vector of "abc" (FIPS 180-2).
    #[test]
    fn dates_and_digests() {
        assert_eq!(civil_from_days(0), (1970, 1, 1));
        assert_eq!(civil_from_days(11_016), (2000, 2, 29));
        assert_eq!(civil_from_days(20_804), (2026, 12, 17));
        assert_eq!(sha256("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
    }
}
