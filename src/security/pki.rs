//! Keys, certificates and S/MIME signatures as SROS2 makes them (`sros2/_utilities.py`), with
//! the `openssl` crate (the OpenSSL RustDDS's security plugins link already): P-256 keys
//! (DDS Security §9.3.1 asks for prime256v1) written as unencrypted PKCS#8, X.509 v3
//! certificates signed with ECDSA-SHA256, valid from one day before now (SROS2's margin for
//! peers whose clocks lag) for 3650 days, a critical `CA:TRUE, pathlen:1` on the CA and a
//! non-critical `CA:FALSE` on an enclave; documents signed as S/MIME, text and detached, with
//! SHA-256 (SROS2's `PKCS7_TEXT | PKCS7_DETACHED`).

use chrono::{DateTime, Utc};
use openssl::asn1::{Asn1Time, Asn1TimeRef};
use openssl::bn::{BigNum, MsbOption};
use openssl::ec::{EcGroup, EcKey};
use openssl::hash::MessageDigest;
use openssl::nid::Nid;
use openssl::pkcs7::{Pkcs7, Pkcs7Flags};
use openssl::pkey::{PKey, Private};
use openssl::stack::Stack;
use openssl::x509::extension::BasicConstraints;
use openssl::x509::{X509, X509Name, X509NameBuilder, X509Ref};

/// An error of OpenSSL, as text.
pub fn ossl(e: openssl::error::ErrorStack) -> String {
    let s = e.to_string();
    if s.is_empty() {
        "OpenSSL error".into()
    } else {
        s
    }
}

/// How long a certificate is valid (SROS2: 3650 days).
pub const VALID_DAYS: i64 = 3650;

/// A new P-256 key.
pub fn new_key() -> Result<PKey<Private>, String> {
    let group = EcGroup::from_curve_name(Nid::X9_62_PRIME256V1).map_err(ossl)?;
    let ec = EcKey::generate(&group).map_err(ossl)?;
    PKey::from_ec_key(ec).map_err(ossl)
}

/// `CN=<cn>`.
pub fn name(cn: &str) -> Result<X509Name, String> {
    let mut b = X509NameBuilder::new().map_err(ossl)?;
    b.append_entry_by_nid(Nid::COMMONNAME, cn).map_err(ossl)?;
    Ok(b.build())
}

/// A certificate for `key` named `subject`: self-signed CA when `issuer` is `None`, else an
/// end-entity certificate signed by the issuer's certificate and key. `from`/`days` set the
/// validity (SROS2: now − 1 day, 3650 days; tests make expired ones).
pub fn certificate(
    key: &PKey<Private>,
    subject: &X509Name,
    issuer: Option<(&X509Ref, &PKey<Private>)>,
    from: i64,
    days: i64,
) -> Result<X509, String> {
    let mut b = X509::builder().map_err(ossl)?;
    b.set_version(2).map_err(ossl)?;
    // A positive random serial of at most 159 bits, as `x509.random_serial_number()`.
    let mut serial = BigNum::new().map_err(ossl)?;
    serial
        .rand(159, MsbOption::MAYBE_ZERO, false)
        .map_err(ossl)?;
    let serial = serial.to_asn1_integer().map_err(ossl)?;
    b.set_serial_number(&serial).map_err(ossl)?;
    b.set_subject_name(subject).map_err(ossl)?;
    match issuer {
        Some((cert, _)) => b.set_issuer_name(cert.subject_name()).map_err(ossl)?,
        None => b.set_issuer_name(subject).map_err(ossl)?,
    }
    let not_before = Asn1Time::from_unix(from).map_err(ossl)?;
    let not_after = Asn1Time::from_unix(from + days * 86_400).map_err(ossl)?;
    b.set_not_before(&not_before).map_err(ossl)?;
    b.set_not_after(&not_after).map_err(ossl)?;
    b.set_pubkey(key).map_err(ossl)?;
    let constraints = match issuer {
        None => BasicConstraints::new().critical().ca().pathlen(1).build(),
        Some(_) => BasicConstraints::new().build(),
    }
    .map_err(ossl)?;
    b.append_extension(constraints).map_err(ossl)?;
    let signer = issuer.map_or(key, |(_, k)| k);
    b.sign(signer, MessageDigest::sha256()).map_err(ossl)?;
    Ok(b.build())
}

/// Now, as Unix seconds, minus SROS2's one-day margin.
pub fn sros2_not_before() -> i64 {
    Utc::now().timestamp() - 86_400
}

/// `content` signed as S/MIME (text, detached), SHA-256 with an EC key.
pub fn smime_sign(cert: &X509Ref, key: &PKey<Private>, content: &[u8]) -> Result<Vec<u8>, String> {
    let flags = Pkcs7Flags::DETACHED | Pkcs7Flags::TEXT;
    let certs = Stack::new().map_err(ossl)?;
    let p7 = Pkcs7::sign(cert, key, &certs, content, flags).map_err(ossl)?;
    p7.to_smime(content, flags).map_err(ossl)
}

/// An ASN.1 time as a UTC date.
pub fn to_utc(t: &Asn1TimeRef) -> Result<DateTime<Utc>, String> {
    let epoch = Asn1Time::from_unix(0).map_err(ossl)?;
    let d = epoch.diff(t).map_err(ossl)?;
    DateTime::from_timestamp(i64::from(d.days) * 86_400 + i64::from(d.secs), 0)
        .ok_or_else(|| "certificate date out of range".to_string())
}

/// `YYYY-MM-DDTHH:MM:SS` (Python's `isoformat()` of a naive UTC time, as SROS2 writes validity).
pub fn iso(t: DateTime<Utc>) -> String {
    t.format("%Y-%m-%dT%H:%M:%S").to_string()
}

/// The certificate's subject as `CN=…,O=…` (short names, in order; `,` and `\` in values
/// escaped as RFC 4514 does).
pub fn subject_string(cert: &X509Ref) -> String {
    cert.subject_name()
        .entries()
        .map(|e| {
            let k = e.object().nid().short_name().unwrap_or("?").to_string();
            // RFC 4514 escaping of the separators, so the pairs split back unchanged.
            let v = e
                .data()
                .to_string()
                .unwrap_or_default()
                .replace('\\', "\\\\")
                .replace(',', "\\,");
            format!("{k}={v}")
        })
        .collect::<Vec<_>>()
        .join(",")
}
