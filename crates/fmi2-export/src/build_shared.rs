//! Items that both the runtime and the build scripts need (a build script's
//! packaging reads them through its build-dependency on this crate): the
//! log categories, the checksum of FMU states, the GUID and the names of
//! FMI 3.0's variables beyond the table.

/// The log categories declared in modelDescription.xml, with their
/// descriptions. Messages with status Warning or worse are always reported;
/// `logEvents` (status OK) only while debug logging is on.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Informational messages: initialisation, the model's notes during steps",
    ),
    (
        "logStatusWarning",
        "Messages of calls that returned fmi2Warning",
    ),
    (
        "logStatusDiscard",
        "Messages of calls that returned fmi2Discard",
    ),
    (
        "logStatusError",
        "Messages of calls that returned fmi2Error",
    ),
    (
        "logStatusFatal",
        "Messages of calls that returned fmi2Fatal",
    ),
    ("logAll", "All of the above"),
];

/// FNV-1a, 64 bit, from a given offset basis: the GUID (two bases) and the
/// checksum of serialized FMU states.
pub fn fnv1a64(basis: u64, bytes: &[u8]) -> u64 {
    bytes.iter().fold(basis, |h, &b| {
        (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3)
    })
}

/// The standard FNV-1a 64 offset basis.
pub const FNV_BASIS: u64 = 0xcbf2_9ce4_8422_2325;

/// A GUID derived from a modelDescription's text (with a placeholder where
/// the GUID goes): two FNV-1a hashes laid out as {8-4-4-4-12}, so any change
/// of the interface changes the GUID.
pub fn guid_of(text: &str) -> String {
    let a = fnv1a64(FNV_BASIS, text.as_bytes());
    let b = fnv1a64(a ^ 0x9e37_79b9_7f4a_7c15, text.as_bytes());
    format!(
        "{{{:08x}-{:04x}-{:04x}-{:04x}-{:012x}}}",
        a >> 32,
        (a >> 16) & 0xffff,
        a & 0xffff,
        b >> 48,
        b & 0xffff_ffff_ffff
    )
}

/// FMI 3.0's independent variable, declared with the value reference after
/// the table's (the table's own variables are all of FMI 2.0's kinds).
pub const INDEPENDENT: &str = "time";

/// The name of event indicator `k` (0-based) as FMI 3.0's modelDescription
/// declares it, after the independent variable: `event_indicator_1` ...
pub fn event_indicator_name(k: usize) -> String {
    format!("event_indicator_{}", k + 1)
}
